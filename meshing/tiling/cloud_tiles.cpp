// SPDX-License-Identifier: GPL-3.0-or-later
#include "tiling/cloud_tiles.h"

#include <map>
#include <tuple>

#include "core/voxel_key.h"

namespace hullmap {
namespace {

using GridKey = std::tuple<std::int64_t, std::int64_t, std::int64_t>;

GridKey gridKeyOf(const Eigen::Vector3f& position, double tile_m) {
  const VoxelKey key = voxelKeyOf(position, tile_m);
  return {key.x, key.y, key.z};
}

}  // namespace

std::vector<CloudTile> cutIntoTiles(const std::vector<Eigen::Vector3f>& points, double tile_m, double overlap_m) {
  // An ordered map: the tiles come out in grid order whatever the points' order.
  std::map<GridKey, std::vector<std::uint32_t>> members;
  const Eigen::Vector3f margin = Eigen::Vector3f::Constant(static_cast<float>(overlap_m));
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    const VoxelKey low = voxelKeyOf(points[i] - margin, tile_m);
    const VoxelKey high = voxelKeyOf(points[i] + margin, tile_m);
    for (std::int64_t x = low.x; x <= high.x; ++x) {
      for (std::int64_t y = low.y; y <= high.y; ++y) {
        for (std::int64_t z = low.z; z <= high.z; ++z) members[{x, y, z}].push_back(i);
      }
    }
  }
  // Cubes reached only through their overlap own no point: no tile.
  std::map<GridKey, bool> occupied;
  for (const Eigen::Vector3f& point : points) occupied[gridKeyOf(point, tile_m)] = true;
  std::vector<CloudTile> tiles;
  for (auto& [key, indices] : members) {
    if (!occupied.count(key)) continue;
    const auto [x, y, z] = key;
    const Eigen::Vector3f low(static_cast<float>(x * tile_m), static_cast<float>(y * tile_m),
                              static_cast<float>(z * tile_m));
    CloudTile tile;
    tile.core = Eigen::AlignedBox3f(low, low + Eigen::Vector3f::Constant(static_cast<float>(tile_m)));
    tile.points = std::move(indices);
    tiles.push_back(std::move(tile));
  }
  return tiles;
}

}  // namespace hullmap
