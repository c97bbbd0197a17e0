// SPDX-License-Identifier: GPL-3.0-or-later
#include "stereo/covisibility.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace hullmap {
namespace {

bool hasDepth(float z) { return z > 0 && std::isfinite(z); }

void checkSize(const cv::Mat1f& depth, const ImageSize& size, const char* which) {
  if (depth.cols != size.width || depth.rows != size.height) {
    throw InputError(std::string("the ") + which + " depth map is " + std::to_string(depth.cols) + " x " +
                     std::to_string(depth.rows) + " px, the rig's cameras " + std::to_string(size.width) + " x " +
                     std::to_string(size.height));
  }
}

// Whether one of the right pixels round `pixel` sees a surface within
// `tolerance` of depth `z`.
bool rightSeesDepth(const cv::Mat1f& right_depth, const Eigen::Vector2d& pixel, double z, double tolerance) {
  const int u0 = static_cast<int>(std::floor(pixel.x())), v0 = static_cast<int>(std::floor(pixel.y()));
  for (int v = v0; v <= v0 + 1; ++v) {
    for (int u = u0; u <= u0 + 1; ++u) {
      if (u < 0 || v < 0 || u >= right_depth.cols || v >= right_depth.rows) continue;
      const float seen = right_depth(v, u);
      if (hasDepth(seen) && std::abs(seen - z) <= tolerance * z) return true;
    }
  }
  return false;
}

}  // namespace

cv::Mat1b covisibleMask(const StereoRig& rig, const cv::Mat1f& left_depth, const cv::Mat1f& right_depth,
                        const CovisibilityOptions& options) {
  checkSize(left_depth, rig.left.imageSize(), "left");
  checkSize(right_depth, rig.right.imageSize(), "right");
  cv::Mat1b mask(left_depth.rows, left_depth.cols, static_cast<unsigned char>(0));
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < left_depth.rows; ++v) {
    for (int u = 0; u < left_depth.cols; ++u) {
      const float z = left_depth(v, u);
      if (!hasDepth(z)) continue;
      const std::optional<Ray> ray = rig.left.backproject(Eigen::Vector2d(u, v), Channel::kGreen);
      if (!ray) continue;
      const std::optional<Eigen::Vector3d> point = ray->pointAtZ(z);
      if (!point) continue;
      const Eigen::Vector3d in_right = rig.right_from_left * *point;
      const std::optional<Eigen::Vector2d> pixel = rig.right.project(in_right, Channel::kGreen);
      if (pixel && rightSeesDepth(right_depth, *pixel, in_right.z(), options.tolerance)) mask(v, u) = 255;
    }
  }
  return mask;
}

}  // namespace hullmap
