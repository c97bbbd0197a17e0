// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/depth_render.h"

namespace hullmap {

cv::Mat1f renderDepth(const Scene& scene, const RefractiveCamera& camera, const RigidTransform& world_from_camera) {
  const ImageSize& size = camera.imageSize();
  cv::Mat1f depth(size.height, size.width, 0.0f);
  const RigidTransform camera_from_world = world_from_camera.inverse();
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const std::optional<Ray> ray = camera.backproject(Eigen::Vector2d(u, v), Channel::kGreen);
      if (!ray) continue;
      const std::optional<SurfaceSample> hit =
          scene.intersect(world_from_camera * ray->origin, world_from_camera.rotation * ray->direction);
      if (!hit) continue;
      depth(v, u) = static_cast<float>((camera_from_world * hit->point).z());
    }
  }
  return depth;
}

}  // namespace hullmap
