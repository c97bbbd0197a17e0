// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/cloud_filters.h"

#include <pcl/common/centroid.h>
#include <pcl/features/feature.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/neighbour_grid.h"

namespace hullmap {

FilteredCloud filterCloud(const std::vector<MergedObservation>& points, const CloudFilterOptions& options) {
  const size_t n = points.size();
  FilteredCloud result;
  result.inlier.assign(n, true);
  result.normal.resize(n);
  for (size_t i = 0; i < n; ++i) result.normal[i] = points[i].depth_normal;
  const int others = std::max(options.outlier_neighbours, options.normal_neighbours);
  if (static_cast<int>(n) <= others) return result;

  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.resize(n);
  std::vector<Eigen::Vector3f> positions(n);
  for (size_t i = 0; i < n; ++i) positions[i] = cloud[i].getVector3fMap() = points[i].position;
  const NeighbourGrid grid(positions, others, NeighbourGrid::Queries::kEveryPoint);

  // Each point's `others` nearest other points, nearest first, and its
  // mean distance to the outlier filter's share of them.
  std::vector<std::uint32_t> neighbours(n * static_cast<size_t>(others));
  std::vector<float> mean_distance(n, 0.0f);
  grid.forEachPointsNearest(others, [&](std::uint32_t point, const std::vector<NeighbourGrid::Neighbour>& nearest) {
    double sum = 0;
    for (int j = 0; j < options.outlier_neighbours; ++j) sum += std::sqrt(nearest[j].first);
    mean_distance[point] = static_cast<float>(sum / options.outlier_neighbours);
    for (int j = 0; j < others; ++j) neighbours[static_cast<size_t>(point) * others + j] = nearest[j].second;
  });

  double sum = 0, sum_squares = 0;
  for (float distance : mean_distance) {
    sum += distance;
    sum_squares += static_cast<double>(distance) * distance;
  }
  // The sample standard deviation, as PCL takes it.
  const double mean = sum / n;
  const double stddev = std::sqrt(std::max(0.0, (sum_squares - sum * sum / n) / (n - 1.0)));
  const double threshold = mean + options.outlier_stddev * stddev;
  for (size_t i = 0; i < n; ++i) result.inlier[i] = mean_distance[i] <= threshold;

#pragma omp parallel
  {
    pcl::Indices plane_points;
#pragma omp for schedule(static)
    for (long i = 0; i < static_cast<long>(n); ++i) {
      if (!result.inlier[i]) continue;
      // The point and its nearest inliers, as PCL's k nearest include the
      // query point itself.
      plane_points.assign(1, static_cast<int>(i));
      for (int j = 0; j < options.normal_neighbours; ++j) {
        const std::uint32_t neighbour = neighbours[static_cast<size_t>(i) * others + j];
        if (result.inlier[neighbour]) plane_points.push_back(static_cast<int>(neighbour));
      }
      if (plane_points.size() < 3) continue;
      Eigen::Matrix3f covariance;
      Eigen::Vector4f centroid;
      if (pcl::computeMeanAndCovarianceMatrix(cloud, plane_points, covariance, centroid) == 0) continue;
      float nx, ny, nz, curvature;
      pcl::solvePlaneParameters(covariance, nx, ny, nz, curvature);
      Eigen::Vector3f normal(nx, ny, nz);
      if (!normal.allFinite() || !(normal.norm() > 0.5f)) continue;
      if (normal.dot(points[i].towards_cameras) < 0) normal = -normal;
      result.normal[i] = normal.normalized();
    }
  }
  return result;
}

}  // namespace hullmap
