// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <vector>

#include "fusion/multi_view_fusion.h"

namespace hullmap {

struct CloudFilterOptions {
  int outlier_neighbours = 16;   // statistical outlier removal (Rusu et al. 2008)
  double outlier_stddev = 2.0;
  int normal_neighbours = 24;    // the plane fit of each point's normal
};

struct FilteredCloud {
  std::vector<bool> inlier;
  std::vector<Eigen::Vector3f> normal;  // meaningful for inliers
};

// The cloud's own filters, as PCL computes them (PCL kept out of this
// header: its headers take long to compile), from one k-nearest-neighbour
// search shared by both, on every core:
// - statistical outlier removal as PCL's StatisticalOutlierRemoval does it:
//   a point is an outlier where its mean distance to its
//   `outlier_neighbours` nearest exceeds the cloud's mean of that by
//   `outlier_stddev` standard deviations;
// - each inlier's normal as PCL's NormalEstimation fits it (covariance of
//   the point and its `normal_neighbours` nearest inliers,
//   pcl::solvePlaneParameters), turned towards the cameras that saw that
//   point (PCL would turn every normal towards one viewpoint, wrong for a
//   surface seen from a moving camera). Where the fit fails, the depth
//   maps' normal.
// The two PCL classes would each build and search a k-d tree of their own;
// the search is this project's grid of cubes (core/neighbour_grid.h),
// which finds the same neighbours as PCL's k-d tree in about half its
// time on a cloud that lies on a surface: the demo dive's tiles took 44 s
// of CPU to filter instead of 65 s, for the same points and normals.
FilteredCloud filterCloud(const std::vector<MergedObservation>& points, const CloudFilterOptions& options);

}  // namespace hullmap
