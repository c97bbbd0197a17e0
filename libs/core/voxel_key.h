// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>

namespace hullmap {

// The cube of side `voxel_m` a point lies in, on a grid fixed to the
// world's origin (so that tiles cut along the same planes).
struct VoxelKey {
  std::int64_t x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& other) const { return x == other.x && y == other.y && z == other.z; }
};

inline VoxelKey voxelKeyOf(const Eigen::Vector3f& position, double voxel_m) {
  return {static_cast<std::int64_t>(std::floor(position.x() / voxel_m)),
          static_cast<std::int64_t>(std::floor(position.y() / voxel_m)),
          static_cast<std::int64_t>(std::floor(position.z() / voxel_m))};
}

// 21 bits of each coordinate (2 km at 1 mm, beyond any hull) mixed into
// one word; keys that agree in those bits only share a bucket, the full
// coordinates are compared.
struct VoxelKeyHash {
  size_t operator()(const VoxelKey& key) const {
    const std::uint64_t mask = (1u << 21) - 1;
    const std::uint64_t packed = (static_cast<std::uint64_t>(key.x) & mask) |
                                 ((static_cast<std::uint64_t>(key.y) & mask) << 21) |
                                 ((static_cast<std::uint64_t>(key.z) & mask) << 42);
    return std::hash<std::uint64_t>()(packed * 0x9E3779B97F4A7C15ull);
  }
};

}  // namespace hullmap
