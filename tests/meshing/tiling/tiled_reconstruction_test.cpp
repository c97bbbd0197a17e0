// SPDX-License-Identifier: GPL-3.0-or-later
// Tiled reconstruction: a plate meshed in tiles is the plate meshed whole,
// joined along the seams, the same on every run; by scale space too.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <set>

#include "cleanup/mesh_cleanup.h"
#include "tiling/tiled_reconstruction.h"

namespace hullmap {
namespace {

// A 10 cm plate z = 0.01 from 1 mm to 101 mm sampled every millimetre,
// jittered in the plane by 0.1 mm and across it by `noise_m`, its normals up.
void plate(double noise_m, std::vector<Eigen::Vector3f>& points, std::vector<Eigen::Vector3f>& normals) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> jitter(-0.0001f, 0.0001f);
  std::normal_distribution<float> across(0, static_cast<float>(noise_m));
  for (int i = 0; i <= 100; ++i) {
    for (int j = 0; j <= 100; ++j) {
      points.emplace_back(0.001f * (i + 1) + jitter(random), 0.001f * (j + 1) + jitter(random),
                          0.01f + (noise_m > 0 ? across(random) : 0));
      normals.emplace_back(0, 0, 1);
    }
  }
}

double areaOf(const std::vector<Eigen::Vector3f>& positions, const std::vector<std::array<std::uint32_t, 3>>& faces) {
  double area = 0;
  for (const auto& f : faces) {
    area += 0.5 * (positions[f[1]] - positions[f[0]]).cross(positions[f[2]] - positions[f[0]]).cast<double>().norm();
  }
  return area;
}

TEST(TiledReconstruction, APlateInNineTilesIsJoinedAlongItsSeams) {
  std::vector<Eigen::Vector3f> points, normals;
  plate(0, points, normals);
  ReconstructionOptions reconstruction;
  reconstruction.smooth_neighbours = 0;
  TilingOptions tiling;
  tiling.tile_m = 0.04;  // cubes from 0 to 0.12 m: 3 x 3 of them hold points
  tiling.overlap_m = 0.01;
  const TiledSurface tiled = reconstructTiles(points, normals, reconstruction, tiling);
  EXPECT_EQ(tiled.tile_seconds.size(), 9u);
  ASSERT_EQ(tiled.positions.size(), points.size());  // advancing front makes no vertex
  // No triangle twice (each belongs to the one tile that holds its centroid).
  std::set<std::array<std::uint32_t, 3>> distinct;
  for (auto triangle : tiled.triangles) {
    std::sort(triangle.begin(), triangle.end());
    EXPECT_TRUE(distinct.insert(triangle).second);
  }
  // Joined: after the cleanup, one piece covering the plate.
  MeshCleanupOptions cleanup;
  cleanup.max_error_m = 0;
  MeshCleanupCounts counts;
  const CleanMesh clean = cleanMesh(tiled.positions, tiled.triangles, cleanup, counts);
  EXPECT_EQ(counts.components_removed, 0);
  EXPECT_LT(counts.faces_not_manifold, static_cast<long>(tiled.triangles.size() / 200));
  // Every face up: the tiles' pieces were turned alike.
  for (const auto& f : clean.faces) {
    ASSERT_GT((clean.positions[f[1]] - clean.positions[f[0]]).cross(clean.positions[f[2]] - clean.positions[f[0]]).z(), 0);
  }
  EXPECT_NEAR(areaOf(clean.positions, clean.faces), 0.01, 0.01 * 0.01);
  // The tiles' triangles joined in the tiles' order, whatever the threads'
  // schedule (on this plate no candidate ties, so the pieces are the same).
  const TiledSurface again = reconstructTiles(points, normals, reconstruction, tiling);
  EXPECT_EQ(again.triangles, tiled.triangles);
}

TEST(TiledReconstruction, ScaleSpaceCoversANoisyPlateOnceThroughItsPoints) {
  std::vector<Eigen::Vector3f> points, normals;
  plate(0.0003, points, normals);
  ReconstructionOptions reconstruction;
  reconstruction.method = ReconstructionMethod::ScaleSpace;
  TilingOptions tiling;
  tiling.tile_m = 0.06;  // 2 x 2 tiles
  const TiledSurface tiled = reconstructTiles(points, normals, reconstruction, tiling);
  EXPECT_EQ(tiled.positions, points);  // it interpolates the points as they are
  // The alpha shape is not a manifold everywhere; after the cleanup that
  // refuses what would break it, seen from above, the plate once within its
  // jagged border: no gap and no triangle over another. (Its area is
  // larger: it follows the noise.)
  MeshCleanupOptions cleanup;
  cleanup.max_error_m = 0;
  cleanup.fill_holes_m = 0;
  MeshCleanupCounts counts;
  const CleanMesh clean = cleanMesh(tiled.positions, tiled.triangles, cleanup, counts);
  double projected = 0;
  for (const auto& f : clean.faces) {
    const Eigen::Vector3f normal = (clean.positions[f[1]] - clean.positions[f[0]]).cross(clean.positions[f[2]] - clean.positions[f[0]]);
    EXPECT_GT(normal.z(), 0);
    projected += 0.5 * normal.z();
  }
  EXPECT_NEAR(projected, 0.01, 0.03 * 0.01);
}

}  // namespace
}  // namespace hullmap
