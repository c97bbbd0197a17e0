// SPDX-License-Identifier: GPL-3.0-or-later
#include "reconstruction/point_thinning.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/voxel_key.h"

namespace hullmap {
namespace {

struct CubeSum {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d colour = Eigen::Vector3d::Zero();
  double confidence = 0, weight = 0;
  std::uint16_t views = 0;
};

}  // namespace

std::vector<FusedPoint> thinToSpacing(const std::vector<FusedPoint>& points, double spacing_m) {
  if (spacing_m <= 0) return points;
  std::unordered_map<VoxelKey, size_t, VoxelKeyHash> cube_of;
  std::vector<CubeSum> sums;
  for (const FusedPoint& point : points) {
    const auto [found, inserted] = cube_of.emplace(voxelKeyOf(point.position, spacing_m), sums.size());
    if (inserted) sums.emplace_back();
    CubeSum& sum = sums[found->second];
    // A point of no confidence (a cloud without the property reads as 1)
    // still counts a little, so that a cube of them has a position.
    const double weight = std::max(static_cast<double>(point.confidence), 1e-3);
    sum.position += weight * point.position.cast<double>();
    sum.normal += weight * point.normal.cast<double>();
    sum.colour += weight * Eigen::Vector3d(point.rgb[0], point.rgb[1], point.rgb[2]);
    sum.confidence += weight * point.confidence;
    sum.weight += weight;
    sum.views = std::max(sum.views, point.views);
  }
  std::vector<FusedPoint> thinned(sums.size());
  for (size_t i = 0; i < sums.size(); ++i) {
    const CubeSum& sum = sums[i];
    FusedPoint& point = thinned[i];
    point.position = (sum.position / sum.weight).cast<float>();
    if (sum.normal.norm() > 0) point.normal = sum.normal.normalized().cast<float>();
    for (int c = 0; c < 3; ++c) {
      point.rgb[c] = static_cast<std::uint8_t>(std::lround(std::clamp(sum.colour[c] / sum.weight, 0.0, 255.0)));
    }
    point.confidence = static_cast<float>(sum.confidence / sum.weight);
    point.views = sum.views;
  }
  return thinned;
}

}  // namespace hullmap
