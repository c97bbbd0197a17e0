// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/fusion_frame.h"

#include <opencv2/imgproc.hpp>

namespace hullmap {

std::optional<Eigen::Vector3f> FusionFrame::cameraPoint(int u, int v) const {
  const float z = depth(v, u);
  if (!(z > 0)) return std::nullopt;
  return rays->pointAtDepth(u, v, z);
}

std::optional<Eigen::Vector3f> FusionFrame::cameraNormal(int u, int v) const {
  const int r = normal_radius_px;
  if (u < r || v < r || u + r >= depth.cols || v + r >= depth.rows || !(depth(v, u) > 0)) return std::nullopt;
  const auto smoothPoint = [&](int x, int y) { return rays->pointAtDepth(x, y, smooth_depth(y, x)); };
  const std::optional<Eigen::Vector3f> left = smoothPoint(u - r, v), right = smoothPoint(u + r, v);
  const std::optional<Eigen::Vector3f> up = smoothPoint(u, v - r), down = smoothPoint(u, v + r);
  if (!left || !right || !up || !down) return std::nullopt;
  Eigen::Vector3f normal = (*right - *left).cross(*down - *up);
  const float length = normal.norm();
  if (!(length > 0)) return std::nullopt;
  normal /= length;
  // Towards the camera: against the ray from the camera to the surface.
  if (normal.dot(*left + *right) > 0) normal = -normal;
  return normal;
}

void smoothDepthForNormals(FusionFrame& frame, int radius_px) {
  cv::Mat1f valid = cv::Mat1f::zeros(frame.depth.size());
  cv::Mat1f depth = cv::Mat1f::zeros(frame.depth.size());
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      if (frame.depth(v, u) > 0) {
        valid(v, u) = 1;
        depth(v, u) = frame.depth(v, u);
      }
    }
  }
  const cv::Size window(2 * radius_px + 1, 2 * radius_px + 1);
  cv::Mat1f depth_sum, valid_share;
  cv::boxFilter(depth, depth_sum, CV_32F, window, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  cv::boxFilter(valid, valid_share, CV_32F, window, cv::Point(-1, -1), true, cv::BORDER_CONSTANT);
  const float window_pixels = static_cast<float>(window.area());
  frame.smooth_depth = cv::Mat1f::zeros(frame.depth.size());
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      if (valid_share(v, u) >= 0.25f) frame.smooth_depth(v, u) = depth_sum(v, u) / (valid_share(v, u) * window_pixels);
    }
  }
  frame.normal_radius_px = radius_px;
}

Eigen::AlignedBox3f worldFootprint(const FusionFrame& frame, int step) {
  Eigen::AlignedBox3f box;
  const Eigen::Matrix3f rotation = frame.world_from_camera.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f translation = frame.world_from_camera.translation.cast<float>();
  for (int v = 0; v < frame.depth.rows; v += step) {
    for (int u = 0; u < frame.depth.cols; u += step) {
      if (const std::optional<Eigen::Vector3f> point = frame.cameraPoint(u, v)) box.extend(rotation * *point + translation);
    }
  }
  return box;
}

}  // namespace hullmap
