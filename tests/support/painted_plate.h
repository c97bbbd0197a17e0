// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <opencv2/core.hpp>

#include "camera/camera_model.h"

namespace hullmap::testing_support {

// A flat plate at camera-frame depth z, painted with one pattern (a few
// pixels a period at 0.6 m) shifted per BGR channel, so that a channel
// sampled where another channel sees shows as an error; and its image as
// a camera forms it exactly, each channel of each pixel showing the paint
// where that channel's own water ray meets the plate.
inline float platePaint(double x, double y, int bgr) {
  const double k = 2 * M_PI / 0.01;
  return static_cast<float>(128 + 60 * std::sin(k * x + bgr) * std::cos(k * y - 0.5 * bgr));
}

inline cv::Mat3b paintedPlateImage(const CameraModel& camera, double z) {
  constexpr Channel kBgr[3] = {Channel::kBlue, Channel::kGreen, Channel::kRed};
  const ImageSize& size = camera.imageSize();
  cv::Mat3b image(size.height, size.width, cv::Vec3b(0, 0, 0));
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      for (int c = 0; c < 3; ++c) {
        const std::optional<Ray> ray = camera.backproject(Eigen::Vector2d(u, v), kBgr[c]);
        const std::optional<Eigen::Vector3d> point = ray ? ray->pointAtZ(z) : std::nullopt;
        if (point) image(v, u)[c] = cv::saturate_cast<uchar>(platePaint(point->x(), point->y(), c));
      }
    }
  }
  return image;
}

}  // namespace hullmap::testing_support
