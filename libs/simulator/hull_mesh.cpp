// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/hull_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <map>
#include <vector>

#include "core/error.h"
#include "simulator/bilge_keel.h"

namespace hullmap {
namespace {

constexpr int kBlock = 8;  // mesh cells per side of a block that may merge

// The grid points and blocks of a patch, and which grid points the mesh uses.
class MeshGrid {
 public:
  MeshGrid(SurfaceAtlas& atlas, const HullAppearance& appearance, const HullForm& hull, const SurfacePatch& patch,
           int stride)
      : stride_(stride) {
    const double spacing = SurfaceAtlas::kSpacingM * stride;
    // Whole blocks, snapped outwards, and no further than the atlas' grid.
    i0_ = kBlock * static_cast<std::int64_t>(std::floor(patch.x0 / spacing / kBlock));
    j0_ = kBlock * static_cast<std::int64_t>(std::floor(patch.s0 / spacing / kBlock));
    const std::int64_t blocks_fit_i = (atlas.gridPointsX() / stride - i0_) / kBlock;
    const std::int64_t blocks_fit_j = (atlas.gridPointsS() / stride - j0_) / kBlock;
    blocks_i_ = static_cast<int>(std::min<std::int64_t>(
        blocks_fit_i, static_cast<std::int64_t>(std::ceil(patch.x1 / spacing / kBlock)) - i0_ / kBlock));
    blocks_j_ = static_cast<int>(std::min<std::int64_t>(
        blocks_fit_j, static_cast<std::int64_t>(std::ceil(patch.s1 / spacing / kBlock)) - j0_ / kBlock));
    points_i_ = blocks_i_ * kBlock + 1;
    points_j_ = blocks_j_ * kBlock + 1;
    // A merged block is a flat chord of the surface: on the bilge only
    // where it sags less than 10 um below the curve (a 4 mm block: 1.3 um).
    const double block_m = kBlock * spacing;
    merge_on_bilge_ = block_m * block_m / (8 * hull.bilge_radius_m) < 1e-5;
    bilge_from_ = hull.sideLength();
    bilge_to_ = hull.sideLength() + hull.bilgeLength();
    heights_.resize(static_cast<size_t>(points_i_) * points_j_);
    if (stride == 1) {
      // Band by band of the atlas' tile rows, releasing the tiles behind.
      for (int band = 0; band < points_j_; band += SurfaceAtlas::kTileCells) {
#pragma omp parallel for schedule(dynamic, 1)
        for (int b = band; b < std::min(points_j_, band + SurfaceAtlas::kTileCells); ++b) {
          for (int a = 0; a < points_i_; ++a) heights_[index(a, b)] = atlas.gridHeight(atlasI(a), atlasJ(b));
        }
        atlas.beginFrame();
      }
    } else {
      // Sampling the atlas sparsely: its grid points' values straight from
      // the appearance it holds, without building whole tiles.
#pragma omp parallel for schedule(dynamic, 1)
      for (int b = 0; b < points_j_; ++b) {
        for (int a = 0; a < points_i_; ++a) heights_[index(a, b)] = appearance.detailAt(x(a), s(b)).height_m;
      }
    }
    flat_.resize(static_cast<size_t>(blocks_i_) * blocks_j_);
    for (int bj = 0; bj < blocks_j_; ++bj) {
      for (int bi = 0; bi < blocks_i_; ++bi) flat_[bj * blocks_i_ + bi] = blockIsFlat(bi, bj);
    }
  }

  int pointsI() const { return points_i_; }
  int pointsJ() const { return points_j_; }
  int blocksI() const { return blocks_i_; }
  int blocksJ() const { return blocks_j_; }
  size_t index(int a, int b) const { return static_cast<size_t>(b) * points_i_ + a; }
  float height(int a, int b) const { return heights_[index(a, b)]; }
  std::int64_t atlasI(int a) const { return (i0_ + a) * stride_; }
  std::int64_t atlasJ(int b) const { return (j0_ + b) * stride_; }
  double x(int a) const { return atlasI(a) * SurfaceAtlas::kSpacingM; }
  double s(int b) const { return atlasJ(b) * SurfaceAtlas::kSpacingM; }
  // Blocks outside the patch count as flat: nothing there shares an edge.
  bool flat(int bi, int bj) const {
    if (bi < 0 || bj < 0 || bi >= blocks_i_ || bj >= blocks_j_) return true;
    return flat_[bj * blocks_i_ + bi];
  }
  // A flat block needs its edge points where a finer neighbour uses them.
  bool needsFan(int bi, int bj) const {
    return !flat(bi - 1, bj) || !flat(bi + 1, bj) || !flat(bi, bj - 1) || !flat(bi, bj + 1);
  }
  // Whether grid point (a, b) is a vertex of the mesh.
  bool used(int a, int b) const {
    const bool on_i = a % kBlock == 0, on_j = b % kBlock == 0;
    if (on_i && on_j) return true;  // every block's corners
    // The blocks that contain the point: one, or two across a block edge.
    const int bi = a / kBlock, bj = b / kBlock;
    const bool centre = a % kBlock == kBlock / 2 && b % kBlock == kBlock / 2;
    if (bi < blocks_i_ && bj < blocks_j_ && !on_i && !on_j) {
      return !flat(bi, bj) || (centre && needsFan(bi, bj));
    }
    if (on_i) return !flat(bi - 1, bj) || !flat(bi, bj);
    return !flat(bi, bj - 1) || !flat(bi, bj);
  }

 private:
  bool blockIsFlat(int bi, int bj) const {
    if (!merge_on_bilge_ && s((bj + 1) * kBlock) > bilge_from_ && s(bj * kBlock) < bilge_to_) return false;
    const float first = height(bi * kBlock, bj * kBlock);
    for (int b = bj * kBlock; b <= (bj + 1) * kBlock; ++b) {
      for (int a = bi * kBlock; a <= (bi + 1) * kBlock; ++a) {
        if (height(a, b) != first) return false;
      }
    }
    return true;
  }

  int stride_;  // atlas cells per mesh cell
  bool merge_on_bilge_ = true;
  double bilge_from_ = 0, bilge_to_ = 0;  // the bilge turn, in s
  std::int64_t i0_ = 0, j0_ = 0;  // the first mesh point, in mesh cells
  int blocks_i_ = 0, blocks_j_ = 0, points_i_ = 0, points_j_ = 0;
  std::vector<float> heights_;
  std::vector<bool> flat_;
};

struct Face {
  std::array<std::int32_t, 3> vertices;
  HullPart part;
  std::int32_t region;
  std::uint8_t level_of_fouling;
};

template <typename Value>
void writeBinary(std::ofstream& out, const Value& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(Value));
}

// The bilge keel's faces that show (its root is inside the hull), where its
// root lies in the patch and for the stretch of it along the patch.
void addBilgeKeel(const BilgeKeelGeometry& geometry, const BilgeKeel& keel, const HullAppearance& appearance,
                  const SurfacePatch& patch, std::vector<Eigen::Vector3f>& vertices, std::vector<Face>& faces) {
  const double x0 = std::max(keel.x_start_m, patch.x0), x1 = std::min(keel.x_end_m, patch.x1);
  if (x0 >= x1 || geometry.rootS() < patch.s0 || geometry.rootS() > patch.s1) return;
  std::array<Eigen::Vector3d, 8> corners = geometry.corners();
  for (int k = 0; k < 8; ++k) corners[k].x() = k & 1 ? x1 : x0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& corner : corners) centre += corner / 8;
  const auto first = static_cast<std::int32_t>(vertices.size());
  for (const Eigen::Vector3d& corner : corners) vertices.push_back(corner.cast<float>());
  // The two sides, the top and the two ends, each as two triangles wound outwards.
  constexpr std::array<std::array<int, 4>, 5> kQuads = {{{0, 1, 5, 4}, {2, 3, 7, 6}, {4, 5, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}}};
  for (const std::array<int, 4>& quad : kQuads) {
    std::array<int, 4> q = quad;
    const Eigen::Vector3d normal = (corners[q[1]] - corners[q[0]]).cross(corners[q[2]] - corners[q[0]]);
    const Eigen::Vector3d face_centre = (corners[q[0]] + corners[q[1]] + corners[q[2]] + corners[q[3]]) / 4;
    if (normal.dot(face_centre - centre) < 0) std::reverse(q.begin(), q.end());
    const int region = appearance.regionAt(face_centre.x(), geometry.rootS());
    const auto level = static_cast<std::uint8_t>(appearance.levelOfFouling(region));
    faces.push_back({{first + q[0], first + q[1], first + q[2]}, HullPart::kBilgeKeel, region, level});
    faces.push_back({{first + q[0], first + q[2], first + q[3]}, HullPart::kBilgeKeel, region, level});
  }
}

}  // namespace

HullPart hullPartAt(const HullForm& hull, const HullAppearance& appearance, double x, double s) {
  if (appearance.structure().inSeaChest(x, s)) return HullPart::kSeaChest;
  if (s <= hull.sideLength()) return HullPart::kSide;
  if (s <= hull.sideLength() + hull.bilgeLength()) return HullPart::kBilge;
  return HullPart::kBottom;
}

MeshSummary writeHullMeshPly(const HullForm& hull, const HullAppearance& appearance, SurfaceAtlas& atlas,
                             const SurfacePatch& patch, int stride_cells, const std::string& path) {
  if (stride_cells < 1) throw InputError("the mesh's stride must be at least one atlas cell");
  if (!(std::isfinite(patch.x0) && std::isfinite(patch.x1) && std::isfinite(patch.s0) && std::isfinite(patch.s1)) ||
      !(patch.x0 >= 0 && patch.s0 >= 0 && patch.x1 > patch.x0 && patch.s1 > patch.s0)) {
    throw InputError("the hull mesh needs a patch of the hull with positive extent");
  }
  const MeshGrid grid(atlas, appearance, hull, patch, stride_cells);
  if (grid.blocksI() < 1 || grid.blocksJ() < 1) throw InputError("the hull mesh's patch lies beyond the hull");
  // Vertex numbers in row order over the used grid points.
  std::vector<std::int32_t> vertex_of(static_cast<size_t>(grid.pointsI()) * grid.pointsJ(), -1);
  std::vector<Eigen::Vector3f> vertices;
  for (int b = 0; b < grid.pointsJ(); ++b) {
    for (int a = 0; a < grid.pointsI(); ++a) {
      if (!grid.used(a, b)) continue;
      vertex_of[grid.index(a, b)] = static_cast<std::int32_t>(vertices.size());
      const double s = grid.s(b);
      const Eigen::Vector3d point = hull.pointAt(grid.x(a), s) + grid.height(a, b) * hull.normalAt(s);
      vertices.push_back(point.cast<float>());
    }
  }

  std::map<int, std::uint8_t> level_of_region;  // computed once per region
  std::vector<Face> faces;
  auto addFace = [&](int a0, int b0, int a1, int b1, int a2, int b2) {
    const double x = (grid.x(a0) + grid.x(a1) + grid.x(a2)) / 3, s = (grid.s(b0) + grid.s(b1) + grid.s(b2)) / 3;
    const int region = appearance.regionAt(x, s);
    auto level = level_of_region.find(region);
    if (level == level_of_region.end()) {
      level = level_of_region.emplace(region, static_cast<std::uint8_t>(appearance.levelOfFouling(region))).first;
    }
    // Callers go round in the order (a, b), (a+1, b), (a+1, b+1): counter-
    // clockwise seen from the water, so the winding gives the outward normal.
    faces.push_back({{vertex_of[grid.index(a0, b0)], vertex_of[grid.index(a1, b1)], vertex_of[grid.index(a2, b2)]},
                     hullPartAt(hull, appearance, x, s), region, level->second});
  };
  for (int bj = 0; bj < grid.blocksJ(); ++bj) {
    for (int bi = 0; bi < grid.blocksI(); ++bi) {
      const int a0 = bi * kBlock, b0 = bj * kBlock, a1 = a0 + kBlock, b1 = b0 + kBlock;
      if (!grid.flat(bi, bj)) {
        // The atlas' own triangles: each cell split from (a, b) to (a+1, b+1).
        for (int b = b0; b < b1; ++b) {
          for (int a = a0; a < a1; ++a) {
            addFace(a, b, a + 1, b, a + 1, b + 1);
            addFace(a, b, a + 1, b + 1, a, b + 1);
          }
        }
      } else if (!grid.needsFan(bi, bj)) {
        addFace(a0, b0, a1, b0, a1, b1);
        addFace(a0, b0, a1, b1, a0, b1);
      } else {
        // A fan from the centre over the used points round the edge, in order.
        std::vector<std::array<int, 2>> ring;
        for (int a = a0; a < a1; ++a) ring.push_back({a, b0});
        for (int b = b0; b < b1; ++b) ring.push_back({a1, b});
        for (int a = a1; a > a0; --a) ring.push_back({a, b1});
        for (int b = b1; b > b0; --b) ring.push_back({a0, b});
        ring.erase(std::remove_if(ring.begin(), ring.end(), [&](const auto& p) { return !grid.used(p[0], p[1]); }),
                   ring.end());
        const int ca = a0 + kBlock / 2, cb = b0 + kBlock / 2;
        for (size_t k = 0; k < ring.size(); ++k) {
          const auto& p = ring[k];
          const auto& q = ring[(k + 1) % ring.size()];
          addFace(ca, cb, p[0], p[1], q[0], q[1]);
        }
      }
    }
  }

  if (const std::optional<BilgeKeel>& keel = appearance.structure().bilge_keel) {
    addBilgeKeel(BilgeKeelGeometry(hull, *keel), *keel, appearance, patch, vertices, faces);
  }

  std::ofstream out(path, std::ios::binary);
  if (!out) throw RuntimeFailure(path + ": cannot write the hull mesh");
  out << "ply\nformat binary_little_endian 1.0\n"
      << "comment hullmap simulated hull: the ground-truth surface, world frame, metres\n"
      << "comment sampled every " << stride_cells * SurfaceAtlas::kSpacingM * 1000
      << " mm (the surface atlas' own grid: 0.5 mm)\n"
      << "comment hull_part: 0 side, 1 bilge, 2 bottom, 3 sea chest, 4 bilge keel; region: see regions.json\n"
      << "element vertex " << vertices.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << faces.size() << "\nproperty list uchar int vertex_indices\n"
      << "property uchar hull_part\nproperty int region\nproperty uchar level_of_fouling\nend_header\n";
  for (const Eigen::Vector3f& v : vertices) {
    for (int k = 0; k < 3; ++k) writeBinary(out, v[k]);
  }
  for (const Face& face : faces) {
    writeBinary(out, static_cast<std::uint8_t>(3));
    for (std::int32_t vertex : face.vertices) writeBinary(out, vertex);
    writeBinary(out, static_cast<std::uint8_t>(face.part));
    writeBinary(out, face.region);
    writeBinary(out, face.level_of_fouling);
  }
  if (!out.flush()) throw RuntimeFailure(path + ": cannot write the hull mesh");
  MeshSummary summary{static_cast<long>(vertices.size()), static_cast<long>(faces.size()), {}};
  for (const auto& [region, level] : level_of_region) summary.regions.insert(region);
  for (const Face& face : faces) summary.regions.insert(face.region);  // the bilge keel's too
  return summary;
}

}  // namespace hullmap
