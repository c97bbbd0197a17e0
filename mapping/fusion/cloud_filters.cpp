// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/cloud_filters.h"

#include <pcl/common/centroid.h>
#include <pcl/features/feature.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>

namespace hullmap {

FilteredCloud filterCloud(const std::vector<MergedObservation>& points, const CloudFilterOptions& options) {
  const size_t n = points.size();
  FilteredCloud result;
  result.inlier.assign(n, true);
  result.normal.resize(n);
  for (size_t i = 0; i < n; ++i) result.normal[i] = points[i].depth_normal;
  // Each point finds itself first: k + 1 neighbours give k others.
  const int k = std::max(options.outlier_neighbours, options.normal_neighbours) + 1;
  if (static_cast<int>(n) < k) return result;

  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->resize(n);
  for (size_t i = 0; i < n; ++i) (*cloud)[i].getVector3fMap() = points[i].position;
  pcl::search::KdTree<pcl::PointXYZ> tree(/*sorted=*/true);  // nearest first
  tree.setInputCloud(cloud);

  std::vector<int> neighbours(n * static_cast<size_t>(k), -1);
  std::vector<float> mean_distance(n, 0.0f);
#pragma omp parallel
  {
    pcl::Indices found;
    std::vector<float> squared;
#pragma omp for schedule(static)
    for (long i = 0; i < static_cast<long>(n); ++i) {
      tree.nearestKSearch((*cloud)[i], k, found, squared);
      double sum = 0;
      int counted = 0;
      for (size_t j = 0; j < found.size(); ++j) {
        neighbours[static_cast<size_t>(i) * k + j] = found[j];
        if (j >= 1 && counted < options.outlier_neighbours) {
          sum += std::sqrt(squared[j]);
          ++counted;
        }
      }
      mean_distance[i] = counted > 0 ? static_cast<float>(sum / counted) : 0.0f;
    }
  }

  double sum = 0, sum_squares = 0;
  for (float distance : mean_distance) {
    sum += distance;
    sum_squares += static_cast<double>(distance) * distance;
  }
  const double mean = sum / n;
  const double stddev = std::sqrt(std::max(0.0, sum_squares / n - mean * mean));
  const double threshold = mean + options.outlier_stddev * stddev;
  for (size_t i = 0; i < n; ++i) result.inlier[i] = mean_distance[i] <= threshold;

#pragma omp parallel
  {
    pcl::Indices plane_points;
#pragma omp for schedule(static)
    for (long i = 0; i < static_cast<long>(n); ++i) {
      if (!result.inlier[i]) continue;
      plane_points.clear();
      for (int j = 0; j <= options.normal_neighbours && j < k; ++j) {
        const int neighbour = neighbours[static_cast<size_t>(i) * k + j];
        if (neighbour >= 0 && result.inlier[neighbour]) plane_points.push_back(neighbour);
      }
      if (plane_points.size() < 3) continue;
      Eigen::Matrix3f covariance;
      Eigen::Vector4f centroid;
      if (pcl::computeMeanAndCovarianceMatrix(*cloud, plane_points, covariance, centroid) == 0) continue;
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
