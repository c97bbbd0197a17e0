// SPDX-License-Identifier: GPL-3.0-or-later
// The fused cloud's filters give what PCL's own classes give, searched with
// PCL's k-d tree: the same inliers as StatisticalOutlierRemoval and the
// same normals as NormalEstimation (up to their sign).
#include <gtest/gtest.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_types.h>

#include <cmath>
#include <random>

#include "fusion/cloud_filters.h"

namespace hullmap {
namespace {

// A wavy plate sampled at random about every millimetre (random, so that
// no two neighbours tie in distance), with noise, and points strewn in
// front of it.
std::vector<MergedObservation> wavyPlateWithStrays() {
  std::mt19937 random(11);
  std::uniform_real_distribution<float> along(0, 0.12f), off(-0.01f, 0.02f);
  std::normal_distribution<float> noise(0, 0.0002f);
  std::vector<MergedObservation> points;
  auto add = [&](float x, float y, float z) {
    MergedObservation point;
    point.position = {x, y, z};
    point.depth_normal = {0, 0, -1};
    point.towards_cameras = {0, 0, -1};
    points.push_back(point);
  };
  for (int i = 0; i < 14400; ++i) {
    const float x = along(random), y = along(random);
    add(x, y, 0.004f * std::sin(x / 0.01f) * std::cos(y / 0.013f) + noise(random));
  }
  for (int i = 0; i < 150; ++i) add(along(random), along(random), off(random));
  return points;
}

pcl::PointCloud<pcl::PointXYZ>::Ptr pclCloudOf(const std::vector<MergedObservation>& points) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const MergedObservation& point : points) cloud->push_back({point.position.x(), point.position.y(), point.position.z()});
  return cloud;
}

TEST(CloudFiltersAgainstPcl, KeepTheInliersStatisticalOutlierRemovalKeeps) {
  const std::vector<MergedObservation> points = wavyPlateWithStrays();
  const CloudFilterOptions options;
  const FilteredCloud filtered = filterCloud(points, options);

  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> removal;
  removal.setInputCloud(pclCloudOf(points));
  removal.setMeanK(options.outlier_neighbours);
  removal.setStddevMulThresh(options.outlier_stddev);
  pcl::Indices kept;
  removal.filter(kept);
  std::vector<bool> pcl_inlier(points.size(), false);
  for (const int index : kept) pcl_inlier[index] = true;

  size_t differ = 0, removed = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    differ += filtered.inlier[i] != pcl_inlier[i];
    removed += !pcl_inlier[i];
  }
  EXPECT_GT(removed, 100u);  // the strays, at least most of them
  EXPECT_EQ(differ, 0u);
}

TEST(CloudFiltersAgainstPcl, FitTheNormalsNormalEstimationFits) {
  const std::vector<MergedObservation> points = wavyPlateWithStrays();
  CloudFilterOptions options;
  options.outlier_stddev = 1e9;  // every point an inlier: PCL's normals are fitted over them all
  const FilteredCloud filtered = filterCloud(points, options);

  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setInputCloud(pclCloudOf(points));
  estimation.setSearchMethod(pcl::search::KdTree<pcl::PointXYZ>::Ptr(new pcl::search::KdTree<pcl::PointXYZ>));
  estimation.setKSearch(options.normal_neighbours + 1);  // PCL's k nearest include the point itself
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);

  size_t differ = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    ASSERT_TRUE(filtered.inlier[i]);
    const Eigen::Vector3f expected = normals[i].getNormalVector3fMap();
    differ += std::abs(filtered.normal[i].dot(expected)) < 1 - 1e-5f;
    EXPECT_LT(filtered.normal[i].z(), 0) << "point " << i << " faces away from the cameras";
  }
  EXPECT_EQ(differ, 0u);
}

}  // namespace
}  // namespace hullmap
