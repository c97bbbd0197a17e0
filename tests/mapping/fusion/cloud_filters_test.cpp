// SPDX-License-Identifier: GPL-3.0-or-later
// The fused cloud's filters: one point per voxel, outliers removed, normals
// fitted and turned towards the cameras.
#include "fusion/cloud_filters.h"

#include <gtest/gtest.h>

#include <random>

#include "fusion/voxel_merge.h"

namespace hullmap {
namespace {

MergedObservation pointAt(const Eigen::Vector3f& position, float weight = 1) {
  MergedObservation point;
  point.position = position;
  point.depth_normal = Eigen::Vector3f(0, 0, 1);
  point.towards_cameras = Eigen::Vector3f(0, 0, -2);  // cameras below the plane z = 0
  point.rgb = {100, 100, 100};
  point.confidence = 0.5f;
  point.weight = weight;
  point.views = 2;
  return point;
}

TEST(VoxelMerge, PointsInOneCubeBecomeTheirWeightedMean) {
  std::vector<MergedObservation> points = {pointAt({0.0002f, 0.0002f, 0}, 1), pointAt({0.0008f, 0.0002f, 0}, 3),
                                           pointAt({0.0015f, 0.0002f, 0}, 1)};
  points[1].views = 5;
  points[1].rgb = {200, 100, 100};
  const std::vector<MergedObservation> merged = mergeVoxels(points, 0.001);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_NEAR(merged[0].position.x(), (0.0002 + 3 * 0.0008) / 4, 1e-9);
  EXPECT_EQ(merged[0].views, 5);
  EXPECT_NEAR(merged[0].rgb[0], 175, 1e-4);
  EXPECT_NEAR(merged[0].weight, 4, 1e-6);
  EXPECT_NEAR(merged[1].position.x(), 0.0015, 1e-9);
  EXPECT_EQ(mergeVoxels(points, 0).size(), 3u);
}

TEST(CloudFilters, OutliersGoAndNormalsFaceTheCameras) {
  // A noisy plane z = 0 sampled every millimetre, and a few points well off it.
  std::mt19937 random(3);
  std::normal_distribution<float> noise(0, 0.0002f);
  std::vector<MergedObservation> points;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) points.push_back(pointAt({0.001f * i, 0.001f * j, noise(random)}));
  }
  const size_t plane = points.size();
  for (int k = 0; k < 5; ++k) points.push_back(pointAt({0.02f * k, 0.05f, 0.01f + 0.002f * k}));
  const FilteredCloud filtered = filterCloud(points, CloudFilterOptions{});
  size_t plane_removed = 0;
  for (size_t i = 0; i < plane; ++i) plane_removed += filtered.inlier[i] ? 0 : 1;
  for (size_t i = plane; i < points.size(); ++i) EXPECT_FALSE(filtered.inlier[i]) << "outlier " << i - plane;
  EXPECT_LT(plane_removed, plane / 100);
  for (size_t i = 0; i < plane; ++i) {
    if (!filtered.inlier[i]) continue;
    ASSERT_LT(filtered.normal[i].z(), -0.9f) << "point " << i;  // towards the cameras below
  }
}

}  // namespace
}  // namespace hullmap
