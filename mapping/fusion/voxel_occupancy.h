// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <bitset>
#include <unordered_map>

#include "core/voxel_key.h"

namespace hullmap {

// Which voxels hold something, for many lookups of nearby voxels in a row
// (the seeds of one frame come in raster order): one bit a voxel, in
// blocks of 8 x 8 x 8 voxels kept in a hash by block, and the last block
// looked up remembered, so most lookups touch no hash at all.
class VoxelOccupancy {
 public:
  explicit VoxelOccupancy(double voxel_m) : voxel_m_(voxel_m) {}

  bool contains(const Eigen::Vector3f& position) {
    const VoxelKey voxel = voxelKeyOf(position, voxel_m_);
    const Block* block = find(blockOf(voxel));
    return block && block->test(bitOf(voxel));
  }
  void insert(const Eigen::Vector3f& position) {
    const VoxelKey voxel = voxelKeyOf(position, voxel_m_);
    const VoxelKey key = blockOf(voxel);
    Block& block = blocks_[key];
    block.set(bitOf(voxel));
    last_key_ = key;
    last_ = &block;  // unordered_map never moves its elements
  }

 private:
  using Block = std::bitset<512>;
  static VoxelKey blockOf(const VoxelKey& voxel) { return {voxel.x >> 3, voxel.y >> 3, voxel.z >> 3}; }
  static size_t bitOf(const VoxelKey& voxel) {
    return static_cast<size_t>((voxel.x & 7) | ((voxel.y & 7) << 3) | ((voxel.z & 7) << 6));
  }
  const Block* find(const VoxelKey& key) {
    if (last_ && key == last_key_) return last_;
    const auto found = blocks_.find(key);
    if (found == blocks_.end()) return nullptr;
    last_key_ = key;
    last_ = &found->second;
    return last_;
  }

  double voxel_m_;
  std::unordered_map<VoxelKey, Block, VoxelKeyHash> blocks_;
  VoxelKey last_key_;
  Block* last_ = nullptr;
};

}  // namespace hullmap
