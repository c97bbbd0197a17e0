// SPDX-License-Identifier: GPL-3.0-or-later
#include "camera/pixel_rays.h"

namespace hullmap {

PixelRays::PixelRays(const CameraModel& camera, Channel channel)
    : width_(camera.imageSize().width), height_(camera.imageSize().height) {
  const size_t pixels = static_cast<size_t>(width_) * height_;
  origins_.assign(pixels, Eigen::Vector3f::Zero());
  directions_.assign(pixels, Eigen::Vector3f::Zero());
#pragma omp parallel for schedule(static)
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const std::optional<Ray> ray = camera.backproject(Eigen::Vector2d(u, v), channel);
      if (!ray || !(ray->direction.z() > 0)) continue;
      const size_t i = static_cast<size_t>(v) * width_ + u;
      origins_[i] = ray->origin.cast<float>();
      directions_[i] = ray->direction.cast<float>();
    }
  }
}

std::optional<Eigen::Vector3f> PixelRays::pointAtDepth(int u, int v, float z) const {
  const size_t i = static_cast<size_t>(v) * width_ + u;
  const Eigen::Vector3f& direction = directions_[i];
  if (!(direction.z() > 0)) return std::nullopt;
  const float along = (z - origins_[i].z()) / direction.z();
  if (!(along > 0)) return std::nullopt;
  return origins_[i] + along * direction;
}

std::optional<PixelRays::FloatRay> PixelRays::ray(int u, int v) const {
  const size_t i = static_cast<size_t>(v) * width_ + u;
  if (!(directions_[i].z() > 0)) return std::nullopt;
  return FloatRay{origins_[i], directions_[i]};
}

}  // namespace hullmap
