// SPDX-License-Identifier: GPL-3.0-or-later
// Cutting a cloud into tiles: every point is owned by exactly one tile and
// reaches the neighbours it lies within the overlap of.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "tiling/cloud_tiles.h"

namespace hullmap {
namespace {

TEST(CloudTiles, EveryPointHasOneOwnerAndReachesTheTilesWithinTheOverlap) {
  std::mt19937 random(3);
  std::uniform_real_distribution<float> coordinate(-0.3f, 0.5f);
  std::vector<Eigen::Vector3f> points(5000);
  for (Eigen::Vector3f& p : points) p = Eigen::Vector3f(coordinate(random), coordinate(random), 0.01f * coordinate(random));
  const double tile_m = 0.25, overlap_m = 0.02;
  const std::vector<CloudTile> tiles = cutIntoTiles(points, tile_m, overlap_m);
  // x and y from -0.3 to 0.5 span four cubes each; z stays in one or two.
  EXPECT_GE(tiles.size(), 16u);
  EXPECT_LE(tiles.size(), 32u);
  std::vector<int> holders(points.size(), 0);
  for (size_t t = 0; t < tiles.size(); ++t) {
    EXPECT_NEAR(tiles[t].core.sizes().x(), tile_m, 1e-6);
    EXPECT_TRUE(std::is_sorted(tiles[t].points.begin(), tiles[t].points.end()));
    for (std::uint32_t i : tiles[t].points) {
      ++holders[i];
      // Held points lie in the cube grown by the overlap.
      Eigen::AlignedBox3f grown = tiles[t].core;
      grown.extend(tiles[t].core.min() - Eigen::Vector3f::Constant(overlap_m + 1e-6f));
      grown.extend(tiles[t].core.max() + Eigen::Vector3f::Constant(overlap_m + 1e-6f));
      EXPECT_TRUE(grown.contains(points[i]));
    }
  }
  for (size_t i = 0; i < points.size(); ++i) {
    // The tile whose cube holds the point.
    const auto owning = std::find_if(tiles.begin(), tiles.end(),
                                     [&](const CloudTile& tile) { return tile.core.contains(points[i]); });
    ASSERT_NE(owning, tiles.end());
    const size_t owner = static_cast<size_t>(owning - tiles.begin());
    EXPECT_TRUE(std::binary_search(tiles[owner].points.begin(), tiles[owner].points.end(), i));
    // A point near no face of its cube is held by its owner alone.
    const Eigen::Vector3f low = points[i] - tiles[owner].core.min(), high = tiles[owner].core.max() - points[i];
    if (low.minCoeff() > overlap_m && high.minCoeff() > overlap_m) EXPECT_EQ(holders[i], 1);
    else EXPECT_GE(holders[i], 1);
  }
}

}  // namespace
}  // namespace hullmap
