// SPDX-License-Identifier: GPL-3.0-or-later
#include "restoration/surface_in_view.h"

#include <cmath>

namespace hullmap {

cv::Mat3f surfaceInView(const PixelRays& green_rays, const RigidTransform& world_from_camera,
                        const MeshRayCaster& mesh) {
  cv::Mat3f surface(green_rays.height(), green_rays.width(), cv::Vec3f(NAN, NAN, NAN));
  const Eigen::Matrix3f rotation = world_from_camera.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f translation = world_from_camera.translation.cast<float>();
#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < surface.rows; ++v) {
    for (int u = 0; u < surface.cols; ++u) {
      const std::optional<PixelRays::FloatRay> ray = green_rays.ray(u, v);
      if (!ray) continue;
      const std::optional<MeshRayCaster::Hit> hit =
          mesh.firstHit(rotation * ray->origin + translation, rotation * ray->direction);
      if (!hit) continue;
      const Eigen::Vector3f point = ray->origin + hit->distance * ray->direction;
      surface(v, u) = cv::Vec3f(point.x(), point.y(), point.z());
    }
  }
  return surface;
}

}  // namespace hullmap
