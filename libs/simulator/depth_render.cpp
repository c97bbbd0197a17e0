// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/depth_render.h"

#include <optional>

#include "core/lanes.h"
#include "simulator/pose_lanes.h"

namespace hullmap {

cv::Mat1f renderDepth(const Scene& scene, const RefractiveCamera& camera, const RigidTransform& world_from_camera) {
  const ImageSize& size = camera.imageSize();
  cv::Mat1f depth(size.height, size.width, 0.0f);
  const PoseLanes to_world =
      PoseLanes::uniform(world_from_camera.rotation.toRotationMatrix(), world_from_camera.translation);
  const RigidTransform camera_from_world = world_from_camera.inverse();
  const PoseLanes to_camera =
      PoseLanes::uniform(camera_from_world.rotation.toRotationMatrix(), camera_from_world.translation);
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < size.height; ++v) {
    // The row's pixel centres, a lane each, traced side by side as the
    // renderer traces its samples (RefractiveCamera::backproject, in two halves).
    for (int first = 0; first < size.width; first += kLanes) {
      LaneVector3 in_air{};
      LaneMask in_view{};
      for (int lane = 0; lane < kLanes && first + lane < size.width; ++lane) {
        const std::optional<Eigen::Vector3d> direction =
            camera.lens().backprojectToDirection(Eigen::Vector2d(first + lane, v));
        if (!direction) continue;
        in_view[lane] = -1;
        in_air.x[lane] = direction->x();
        in_air.y[lane] = direction->y();
        in_air.z[lane] = direction->z();
      }
      if (!any(in_view)) continue;
      LaneVector3 origin, direction;
      const LaneMask traced = in_view & camera.raysThroughPort(in_air, Channel::kGreen, origin, direction);
      if (!any(traced)) continue;
      const Scene::LaneHits hits = scene.intersectLanes(to_world * origin, to_world.rotate(direction), traced);
      const Lanes z = (to_camera * hits.point).z;
      for (int lane = 0; lane < kLanes; ++lane) {
        if (hits.hit[lane]) depth(v, first + lane) = static_cast<float>(z[lane]);
      }
    }
  }
  return depth;
}

}  // namespace hullmap
