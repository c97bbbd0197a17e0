// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/mesh_ray_caster.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace hullmap {
namespace {

// A wavy sheet of n x n squares, two triangles each, over [0, 1]^2 at z
// about 1, and a small square in front of part of it.
TriangleMesh wavySheetWithAPatchInFront(int n) {
  TriangleMesh mesh;
  const auto height = [](float x, float y) { return 1 + 0.05f * std::sin(9 * x) * std::cos(7 * y); };
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const float x = static_cast<float>(i) / n, y = static_cast<float>(j) / n;
      mesh.positions.emplace_back(x, y, height(x, y));
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      mesh.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  const auto first = static_cast<std::uint32_t>(mesh.positions.size());
  for (const auto& [x, y] : {std::pair{0.3f, 0.3f}, {0.6f, 0.3f}, {0.6f, 0.6f}, {0.3f, 0.6f}}) {
    mesh.positions.emplace_back(x, y, 0.5f);
  }
  mesh.faces.push_back({first, first + 1, first + 2});
  mesh.faces.push_back({first, first + 2, first + 3});
  return mesh;
}

// The first hit by testing every face (Moller-Trumbore, in double).
std::optional<double> bruteForceFirstHit(const TriangleMesh& mesh, const Eigen::Vector3f& origin,
                                         const Eigen::Vector3f& direction) {
  std::optional<double> best;
  const Eigen::Vector3d o = origin.cast<double>(), d = direction.cast<double>();
  for (const auto& [a, b, c] : mesh.faces) {
    const Eigen::Vector3d p0 = mesh.positions[a].cast<double>();
    const Eigen::Vector3d e1 = mesh.positions[b].cast<double>() - p0, e2 = mesh.positions[c].cast<double>() - p0;
    const Eigen::Vector3d p = d.cross(e2);
    const double determinant = e1.dot(p);
    if (determinant == 0) continue;
    const Eigen::Vector3d s = o - p0;
    const double u = s.dot(p) / determinant;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / determinant;
    const double t = e2.dot(q) / determinant;
    if (u >= 0 && v >= 0 && u + v <= 1 && t > 0 && (!best || t < *best)) best = t;
  }
  return best;
}

TEST(MeshRayCaster, FindsTheFirstHitAsTestingEveryFaceDoes) {
  const TriangleMesh mesh = wavySheetWithAPatchInFront(40);
  const MeshRayCaster caster(mesh);
  std::mt19937 random(5);
  std::uniform_real_distribution<float> across(-0.2f, 1.2f), tilt(-0.4f, 0.4f);
  int hits = 0, patch_hits = 0;
  for (int r = 0; r < 3000; ++r) {
    // From in front of the sheet, and now and then from behind it.
    const bool behind = r % 10 == 0;
    const Eigen::Vector3f origin(across(random), across(random), behind ? 2.0f : 0.0f);
    const Eigen::Vector3f direction = Eigen::Vector3f(tilt(random), tilt(random), behind ? -1.0f : 1.0f).normalized();
    const std::optional<double> expected = bruteForceFirstHit(mesh, origin, direction);
    const std::optional<MeshRayCaster::Hit> hit = caster.firstHit(origin, direction);
    ASSERT_EQ(hit.has_value(), expected.has_value()) << "ray " << r;
    if (!hit) continue;
    ++hits;
    patch_hits += hit->face >= mesh.faces.size() - 2;
    ASSERT_NEAR(hit->distance, *expected, 1e-5) << "ray " << r;
    // The face it names holds the point.
    const Eigen::Vector3f point = origin + hit->distance * direction;
    const auto& [a, b, c] = mesh.faces[hit->face];
    const Eigen::Vector3f normal = (mesh.positions[b] - mesh.positions[a]).cross(mesh.positions[c] - mesh.positions[a]);
    EXPECT_NEAR(normal.normalized().dot(point - mesh.positions[a]), 0, 1e-5) << "ray " << r;
  }
  EXPECT_GT(hits, 1000);
  EXPECT_GT(patch_hits, 100);
}

TEST(MeshRayCaster, StopsAtTheGivenDistanceAndMissesWhatIsNotThere) {
  const TriangleMesh mesh = wavySheetWithAPatchInFront(8);
  const MeshRayCaster caster(mesh);
  const Eigen::Vector3f origin(0.45f, 0.45f, 0), forward(0, 0, 1);
  ASSERT_TRUE(caster.firstHit(origin, forward));
  EXPECT_NEAR(caster.firstHit(origin, forward)->distance, 0.5f, 1e-6);  // the patch in front
  EXPECT_FALSE(caster.firstHit(origin, forward, 0.4f));
  EXPECT_FALSE(caster.firstHit(origin, -forward));             // away from the mesh
  EXPECT_FALSE(caster.firstHit({5, 5, 0}, forward));           // beside it
  EXPECT_FALSE(MeshRayCaster(TriangleMesh{}).firstHit(origin, forward));
}

}  // namespace
}  // namespace hullmap
