// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>

#include "camera/camera_model.h"
#include "dataset/triangle_mesh.h"
#include "restoration/channel_sampling.h"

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
  const ImageSize& size = camera.imageSize();
  cv::Mat3b image(size.height, size.width, cv::Vec3b(0, 0, 0));
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      for (int c = 0; c < 3; ++c) {
        const std::optional<Ray> ray = camera.backproject(Eigen::Vector2d(u, v), channelOfBgr(c));
        const std::optional<Eigen::Vector3d> point = ray ? ray->pointAtZ(z) : std::nullopt;
        if (point) image(v, u)[c] = cv::saturate_cast<uchar>(platePaint(point->x(), point->y(), c));
      }
    }
  }
  return image;
}

// A square plate of n x n squares, two faces each, across
// [-half_width, half_width]^2 at depth z, appended to `mesh`; its first face.
inline std::uint32_t appendPlate(TriangleMesh& mesh, int n, double half_width, double z) {
  const auto first_vertex = static_cast<std::uint32_t>(mesh.positions.size());
  const auto first_face = static_cast<std::uint32_t>(mesh.faces.size());
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      mesh.positions.emplace_back(static_cast<float>(-half_width + 2 * half_width * i / n),
                                  static_cast<float>(-half_width + 2 * half_width * j / n), static_cast<float>(z));
    }
  }
  const auto at = [&](int i, int j) { return first_vertex + static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      mesh.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return first_face;
}

}  // namespace hullmap::testing_support
