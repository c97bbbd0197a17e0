// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "calibration/checkerboard.h"
#include "camera/lens.h"

namespace hullmap {

// Boards, corners and lenses in the types OpenCV's calibration functions take.
inline std::vector<cv::Point3f> objectPoints(const CheckerboardGeometry& board) {
  std::vector<cv::Point3f> points;
  for (const Eigen::Vector3d& corner : checkerboardCorners(board)) points.emplace_back(corner.x(), corner.y(), corner.z());
  return points;
}

inline std::vector<cv::Point2f> imagePoints(const std::vector<Eigen::Vector2d>& corners) {
  std::vector<cv::Point2f> points;
  for (const Eigen::Vector2d& corner : corners) points.emplace_back(corner.x(), corner.y());
  return points;
}

inline cv::Mat cameraMatrix(const Intrinsics& k) {
  return (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
}

// OpenCV's eight coefficients k1 k2 p1 p2 k3 k4 k5 k6.
inline cv::Mat distortionVector(const Distortion& distortion) {
  cv::Mat d(1, 8, CV_64F);
  for (int i = 0; i < 8; ++i) d.at<double>(i) = distortion.coefficients[i];
  return d;
}

}  // namespace hullmap
