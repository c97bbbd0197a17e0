// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/hull_mesh.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unordered_map>

#include "core/atomic_file.h"
#include "dataset/depth_map_file.h"
#include "dataset/trajectory.h"
#include "rig/default_rig.h"
#include "simulator/hull_scene.h"
#include "simulator/simulate.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

struct PlyMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> faces;
  std::vector<int> part, region, level;
};

// Reads the binary PLY that writeHullMeshPly writes, checking its header.
PlyMesh readHullMesh(const std::string& path) {
  const std::string bytes = readFile(path);
  const size_t end = bytes.find("end_header\n");
  EXPECT_NE(end, std::string::npos);
  std::istringstream header(bytes.substr(0, end));
  std::string line;
  long vertex_count = 0, face_count = 0;
  std::vector<std::string> properties;
  while (std::getline(header, line)) {
    std::istringstream words(line);
    std::string word, element;
    words >> word;
    if (word == "element") {
      words >> element;
      (element == "vertex" ? vertex_count : face_count) = [&] { long n; words >> n; return n; }();
    } else if (word == "property") {
      properties.push_back(line);
    }
  }
  EXPECT_NE(bytes.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_EQ(properties.size(), 7u);
  PlyMesh mesh;
  const char* data = bytes.data() + end + std::strlen("end_header\n");
  auto take = [&](auto& value) {
    std::memcpy(&value, data, sizeof(value));
    data += sizeof(value);
  };
  for (long k = 0; k < vertex_count; ++k) {
    float xyz[3];
    for (float& c : xyz) take(c);
    mesh.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
  }
  for (long k = 0; k < face_count; ++k) {
    std::uint8_t corners, part, level;
    std::int32_t indices[3], region;
    take(corners);
    EXPECT_EQ(corners, 3);
    for (std::int32_t& index : indices) take(index);
    take(part);
    take(region);
    take(level);
    mesh.faces.push_back({indices[0], indices[1], indices[2]});
    mesh.part.push_back(part);
    mesh.region.push_back(region);
    mesh.level.push_back(level);
  }
  EXPECT_EQ(data, bytes.data() + bytes.size());
  return mesh;
}

// The closest point of triangle abc to p, by the region of the triangle's
// plane that p projects into (vertex, edge or face).
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denominator = 1 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

// Triangles binned by the cells of a 2 mm grid their bounding boxes overlap.
class TriangleIndex {
 public:
  explicit TriangleIndex(const PlyMesh& mesh) : mesh_(mesh) {
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
      Eigen::Vector3d low = mesh.vertices[mesh.faces[f][0]], high = low;
      for (int corner : mesh.faces[f]) {
        low = low.cwiseMin(mesh.vertices[corner]);
        high = high.cwiseMax(mesh.vertices[corner]);
      }
      const Eigen::Vector3i from = cell(low), to = cell(high);
      for (int i = from.x(); i <= to.x(); ++i)
        for (int j = from.y(); j <= to.y(); ++j)
          for (int k = from.z(); k <= to.z(); ++k) cells_[key({i, j, k})].push_back(static_cast<int>(f));
    }
  }
  // The distance from p to the mesh, searching the cells round p.
  double distance(const Eigen::Vector3d& p) const {
    double best = INFINITY;
    const Eigen::Vector3i centre = cell(p);
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          const auto found = cells_.find(key(centre + Eigen::Vector3i(i, j, k)));
          if (found == cells_.end()) continue;
          for (int f : found->second) {
            const auto& face = mesh_.faces[f];
            best = std::min(best, (p - closestPointOnTriangle(p, mesh_.vertices[face[0]], mesh_.vertices[face[1]],
                                                              mesh_.vertices[face[2]])).norm());
          }
        }
    return best;
  }

 private:
  static Eigen::Vector3i cell(const Eigen::Vector3d& p) { return (p / 0.002).array().floor().cast<int>(); }
  static std::int64_t key(const Eigen::Vector3i& c) {
    return (static_cast<std::int64_t>(c.x()) * 73856093) ^ (static_cast<std::int64_t>(c.y()) * 19349663) ^
           (static_cast<std::int64_t>(c.z()) * 83492791);
  }
  const PlyMesh& mesh_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

TEST(HullMesh, TheGroundTruthDepthLiesOnTheGroundTruthMesh) {
  char folder[] = "/tmp/hullmap-mesh-XXXXXX";
  ASSERT_NE(mkdtemp(folder), nullptr);
  const fs::path root = folder;
  SimulationOptions options;
  options.preset = "tiny";
  options.frames = 1;
  options.output_folder = (root / "dive").string();
  simulateDive(options);
  const fs::path truth = root / "dive" / "ground_truth";
  const PlyMesh mesh = readHullMesh((truth / "hull_mesh.ply").string());
  const std::vector<StampedPose> poses = parseTum(readFile((truth / "poses.tum").string()), "poses.tum");
  const StereoRig rig = defaultRig();
  const TriangleIndex index(mesh);

  // Back-project the stored depth of the left and right images through the
  // exact camera and measure the distance to the mesh.
  double worst = 0;
  int measured = 0;
  for (const char* side : {"left", "right"}) {
    const RefractiveCamera& camera = std::string(side) == "left" ? rig.left : rig.right;
    const RigidTransform world_from_camera = std::string(side) == "left"
                                                 ? poses[0].world_from_camera
                                                 : poses[0].world_from_camera * rig.right_from_left.inverse();
    const cv::Mat depth = readDepthMapFile((truth / "depth" / (std::string(side) + "_000000.tiff")).string());
    ASSERT_EQ(depth.type(), CV_32FC1);
    for (int v = 3; v < depth.rows; v += 9) {
      for (int u = 5; u < depth.cols; u += 9) {
        const float z = depth.at<float>(v, u);
        if (z <= 0) continue;
        const std::optional<Ray> ray = camera.backproject(Eigen::Vector2d(u, v), Channel::kGreen);
        ASSERT_TRUE(ray);
        const Eigen::Vector3d point = *ray->pointAtZ(z);
        worst = std::max(worst, index.distance(world_from_camera * point));
        ++measured;
      }
    }
  }
  EXPECT_GT(measured, 15000);
  // float32 depth at 0.6 m keeps about 0.06 um; the mesh's float vertices
  // about 0.5 um at 10 m: what remains is the triangulation itself.
  EXPECT_LT(worst, 1e-4) << "metres";
  std::printf("worst distance from the depth maps to the mesh: %.3g m over %d pixels\n", worst, measured);

  // Every face carries the Level of Fouling that regions.json gives its region.
  const nlohmann::json regions = nlohmann::json::parse(readFile((truth / "regions.json").string()));
  std::map<int, int> level_of;
  for (const auto& region : regions["regions"]) level_of[region["region"]] = region["level_of_fouling"];
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    ASSERT_EQ(level_of.count(mesh.region[f]), 1u) << mesh.region[f];
    ASSERT_EQ(mesh.level[f], level_of[mesh.region[f]]);
    ASSERT_EQ(mesh.part[f], static_cast<int>(HullPart::kSide));
  }
  // Faces wind outwards, towards the camera.
  const Eigen::Vector3d towards_camera = poses[0].world_from_camera.translation;
  int outward = 0;
  for (const auto& face : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices[face[0]];
    const Eigen::Vector3d normal = (mesh.vertices[face[1]] - a).cross(mesh.vertices[face[2]] - a);
    outward += normal.dot(towards_camera - a) > 0;
  }
  EXPECT_GT(outward, static_cast<int>(mesh.faces.size() * 95 / 100));
  fs::remove_all(root);
}

TEST(HullMesh, HoldsTheBilgeKeelWhereRaysMeetIt) {
  char folder[] = "/tmp/hullmap-keel-XXXXXX";
  ASSERT_NE(mkdtemp(folder), nullptr);
  const HullForm hull{30, 6, 5, 1.5};
  HullStructure structure;
  structure.bilge_keel = BilgeKeel{};
  const HullAppearance appearance(2, structure);
  HullScene scene(hull, appearance);
  ASSERT_TRUE(scene.bilgeKeel());
  const double root = scene.bilgeKeel()->rootS();
  const std::string path = std::string(folder) + "/keel.ply";
  writeHullMeshPly(hull, appearance, scene.atlas(), {10, 10.2, root - 0.1, root + 0.1}, 1, path);
  const PlyMesh mesh = readHullMesh(path);
  const TriangleIndex index(mesh);
  int on_keel = 0, keel_faces = 0;
  for (int part : mesh.part) keel_faces += part == static_cast<int>(HullPart::kBilgeKeel);
  EXPECT_EQ(keel_faces, 10);
  // Rays from a camera 0.6 m off the hull beside the keel, sweeping across it.
  const Eigen::Vector3d normal = hull.normalAt(root), across = hull.sectionTangentAt(root);
  const Eigen::Vector3d camera = hull.pointAt(10.1, root) + 0.6 * normal + 0.25 * across;
  double worst = 0;
  for (int k = 0; k <= 40; ++k) {
    const Eigen::Vector3d target = hull.pointAt(10.1, root - 0.09 + 0.0045 * k);
    const Eigen::Vector3d direction = (target - camera).normalized();
    const std::optional<SurfaceSample> hit = scene.intersect(camera, direction);
    ASSERT_TRUE(hit);
    on_keel += std::abs(across.dot(hit->point - hull.pointAt(hit->point.x(), root))) < 0.0076;
    worst = std::max(worst, index.distance(hit->point));
  }
  EXPECT_GT(on_keel, 3);  // the keel hides part of the hull behind it
  EXPECT_LT(worst, 1e-4);
  fs::remove_all(folder);
}

}  // namespace
}  // namespace hullmap
