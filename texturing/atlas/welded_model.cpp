// SPDX-License-Identifier: GPL-3.0-or-later
#include "atlas/welded_model.h"

#include <algorithm>
#include <cstring>
#include <unordered_map>

namespace hullmap {
namespace {

struct PositionBits {
  std::uint32_t x, y, z;
  bool operator==(const PositionBits& other) const { return x == other.x && y == other.y && z == other.z; }
};
struct PositionBitsHash {
  size_t operator()(const PositionBits& bits) const {
    return (static_cast<size_t>(bits.x) * 73856093u) ^ (static_cast<size_t>(bits.y) * 19349663u) ^
           (static_cast<size_t>(bits.z) * 83492791u);
  }
};

class Welder {
 public:
  explicit Welder(WeldedModel& welded) : welded_(welded) {}

  void addFaces(const std::vector<Eigen::Vector3f>& positions, const std::vector<std::array<std::uint32_t, 3>>& faces,
                int page) {
    for (std::uint32_t f = 0; f < faces.size(); ++f) {
      std::array<std::uint32_t, 3> face{};
      for (int i = 0; i < 3; ++i) face[i] = vertexAt(positions[faces[f][i]]);
      welded_.mesh.faces.push_back(face);
      welded_.page.push_back(page);
      welded_.face_in_page.push_back(f);
    }
  }

 private:
  std::uint32_t vertexAt(const Eigen::Vector3f& position) {
    PositionBits bits{};
    std::memcpy(&bits.x, &position.x(), 4);
    std::memcpy(&bits.y, &position.y(), 4);
    std::memcpy(&bits.z, &position.z(), 4);
    const auto [entry, inserted] = index_.emplace(bits, static_cast<std::uint32_t>(welded_.mesh.positions.size()));
    if (inserted) welded_.mesh.positions.push_back(position);
    return entry->second;
  }

  WeldedModel& welded_;
  std::unordered_map<PositionBits, std::uint32_t, PositionBitsHash> index_;
};

}  // namespace

WeldedModel weldModel(const TexturedMesh& model) {
  WeldedModel welded;
  Welder welder(welded);
  for (size_t p = 0; p < model.pages.size(); ++p) {
    welder.addFaces(model.pages[p].positions, model.pages[p].faces, static_cast<int>(p));
  }
  welder.addFaces(model.untextured.positions, model.untextured.faces, WeldedModel::kUntextured);
  return welded;
}

std::optional<Eigen::Vector2d> halfATexelInside(const Eigen::Vector2d& on_edge, const Eigen::Vector2d& along,
                                                const Eigen::Vector2d& opposite) {
  Eigen::Vector2d inward(-along.y(), along.x());
  if (inward.dot(opposite - on_edge) < 0) inward = -inward;
  if (!(inward.norm() > 0)) return std::nullopt;
  return on_edge + 0.5 * inward.normalized();
}

const Eigen::Vector2f& cornerUv(const TexturedMesh& model, const WeldedModel& welded, std::uint32_t face, int corner) {
  const TexturePage& page = model.pages[welded.page[face]];
  return page.uvs[page.faces[welded.face_in_page[face]][corner]];
}

std::vector<SeamEdge> seamEdges(const TexturedMesh& model, const WeldedModel& welded) {
  const auto& faces = welded.mesh.faces;
  std::vector<SeamEdge> seams;
  std::unordered_map<std::uint64_t, SeamEdge::Side> first_of_edge;
  for (std::uint32_t f = 0; f < faces.size(); ++f) {
    if (welded.page[f] == WeldedModel::kUntextured) continue;
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      const std::uint32_t a = faces[f][i], b = faces[f][j];
      const std::uint64_t edge = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      const SeamEdge::Side here = a < b ? SeamEdge::Side{f, i, j} : SeamEdge::Side{f, j, i};
      const auto [found, inserted] = first_of_edge.emplace(edge, here);
      if (inserted) continue;
      const SeamEdge::Side there = found->second;
      const bool same_chart = welded.page[there.face] == welded.page[f] &&
                              cornerUv(model, welded, there.face, there.start) == cornerUv(model, welded, f, here.start) &&
                              cornerUv(model, welded, there.face, there.end) == cornerUv(model, welded, f, here.end);
      if (!same_chart) seams.push_back({there, here});
    }
  }
  return seams;
}

}  // namespace hullmap
