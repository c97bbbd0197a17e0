// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/image_footprints.h"

namespace hullmap {

std::vector<std::vector<Eigen::Vector2d>> imageFootprints(const HullForm& hull, const std::vector<FrameView>& views) {
  std::vector<std::vector<Eigen::Vector2d>> footprints(views.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long v = 0; v < static_cast<long>(views.size()); ++v) {
    const FrameView& view = views[v];
    const ImageSize& size = view.camera->imageSize();
    // The border, clockwise from the top-left corner, 32 steps a side.
    constexpr int kSteps = 32;
    std::vector<Eigen::Vector2d> border;
    const double right = size.width - 0.5, bottom = size.height - 0.5;
    for (int k = 0; k < kSteps; ++k) border.emplace_back(-0.5 + k * (right + 0.5) / kSteps, -0.5);
    for (int k = 0; k < kSteps; ++k) border.emplace_back(right, -0.5 + k * (bottom + 0.5) / kSteps);
    for (int k = 0; k < kSteps; ++k) border.emplace_back(right - k * (right + 0.5) / kSteps, bottom);
    for (int k = 0; k < kSteps; ++k) border.emplace_back(-0.5, bottom - k * (bottom + 0.5) / kSteps);
    std::vector<Eigen::Vector2d> polygon;
    for (const Eigen::Vector2d& pixel : border) {
      const std::optional<Ray> ray = view.camera->backproject(pixel, Channel::kGreen);
      if (!ray) continue;
      const std::optional<HullHit> hit = intersectHull(hull, view.world_from_camera * ray->origin,
                                                       (view.world_from_camera.rotation * ray->direction).normalized());
      if (hit) polygon.emplace_back(hit->x, hit->s);
    }
    // A polygon from a few rays that met the hull would not be the image's.
    if (polygon.size() >= border.size() * 9 / 10) footprints[v] = std::move(polygon);
  }
  return footprints;
}

}  // namespace hullmap
