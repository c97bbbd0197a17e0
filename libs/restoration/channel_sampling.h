// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>

#include "camera/camera_model.h"

namespace hullmap {

// Channel `bgr` (OpenCV's order: 0 blue, 1 green, 2 red) of an 8-bit
// BGR image at the sub-pixel position (x, y), pixel centres at integers,
// bilinear; nullopt where the 2 x 2 neighbourhood leaves the image.
inline std::optional<float> bilinearSample(const cv::Mat3b& image, double x, double y, int bgr) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (!(x0 >= 0 && y0 >= 0 && x0 + 1 < image.cols && y0 + 1 < image.rows)) return std::nullopt;
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const auto at = [&](int row, int column) { return static_cast<float>(image(row, column)[bgr]); };
  return (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x0 + 1)) + fy * ((1 - fx) * at(y0 + 1, x0) + fx * at(y0 + 1, x0 + 1));
}

// The colour channel of a BGR index.
inline Channel channelOfBgr(int bgr) {
  constexpr Channel kBgr[3] = {Channel::kBlue, Channel::kGreen, Channel::kRed};
  return kBgr[bgr];
}

// Channel `bgr` of a camera's raw BGR image where that channel's own exact
// projection of `point` (camera frame, metres) lands: what the camera
// recorded of the point in that colour, free of the port's chromatic
// aberration. nullopt where the point does not project into the image.
inline std::optional<float> channelSeenAt(const cv::Mat3b& image, const CameraModel& camera,
                                          const Eigen::Vector3d& point, int bgr) {
  const std::optional<Eigen::Vector2d> pixel = camera.project(point, channelOfBgr(bgr));
  return pixel ? bilinearSample(image, pixel->x(), pixel->y(), bgr) : std::nullopt;
}

// A sample rounded to an 8-bit value.
inline uchar toByte(float value) { return static_cast<uchar>(std::clamp(std::lround(value), 0l, 255l)); }

}  // namespace hullmap
