// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/voxel_merge.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "core/voxel_key.h"

namespace hullmap {
namespace {

}  // namespace

std::vector<MergedObservation> mergeVoxels(const std::vector<MergedObservation>& points, double voxel_m) {
  if (!(voxel_m > 0)) return points;
  std::unordered_map<VoxelKey, size_t, VoxelKeyHash> voxel_of;
  voxel_of.reserve(points.size());
  std::vector<MergedObservation> sums;
  for (const MergedObservation& point : points) {
    const auto [found, inserted] = voxel_of.emplace(voxelKeyOf(point.position, voxel_m), sums.size());
    if (inserted) {
      sums.emplace_back();
      sums.back().position.setZero();
    }
    MergedObservation& sum = sums[found->second];
    const float w = point.weight;
    sum.position += w * point.position;
    sum.depth_normal += w * point.depth_normal;
    sum.towards_cameras += point.towards_cameras;
    for (int c = 0; c < 3; ++c) sum.rgb[c] += w * point.rgb[c];
    sum.confidence += w * point.confidence;
    sum.weight += w;
    sum.views = std::max(sum.views, point.views);
  }
  for (MergedObservation& sum : sums) {
    sum.position /= sum.weight;
    sum.depth_normal.normalize();
    for (float& channel : sum.rgb) channel /= sum.weight;
    sum.confidence /= sum.weight;
  }
  return sums;
}

}  // namespace hullmap
