// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/face_visibility.h"

#include <algorithm>
#include <cmath>

namespace hullmap {
namespace {

// Whether the view's camera sees the world point unhidden, part of `face`.
bool seesPoint(const FrameView& view, const MeshRayCaster& caster, const Eigen::Vector3d& world, std::uint32_t face,
               double tolerance_m) {
  const Eigen::Vector3d in_camera = view.camera_from_world * world;
  const std::optional<Eigen::Vector2d> pixel = view.camera->project(in_camera, Channel::kGreen);
  if (!pixel) return false;
  const std::optional<Ray> ray = view.camera->backproject(*pixel, Channel::kGreen);
  if (!ray) return false;
  const Eigen::Vector3d origin = view.world_from_camera * ray->origin;
  const Eigen::Vector3d direction = view.world_from_camera.rotation * ray->direction;
  const double expected = (world - origin).dot(direction);
  const std::optional<MeshRayCaster::Hit> hit = caster.firstHit(
      origin.cast<float>(), direction.cast<float>(), static_cast<float>(expected + tolerance_m));
  return !hit || hit->face == face || hit->distance >= expected - tolerance_m;
}

}  // namespace

std::vector<std::vector<FaceView>> visibleViews(const TriangleMesh& mesh, const MeshRayCaster& caster,
                                                const std::vector<FrameView>& views,
                                                const FaceVisibilityOptions& options) {
  const double min_cosine = std::cos(options.max_angle_rad);
  // Each view's faces apart, merged in view order: the same lists on any
  // number of threads.
  std::vector<std::vector<std::pair<std::uint32_t, float>>> seen_by(views.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long v = 0; v < static_cast<long>(views.size()); ++v) {
    const FrameView& view = views[v];
    const Eigen::Vector3d centre = view.world_from_camera.translation;
    for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
      const auto& [a, b, c] = mesh.faces[f];
      const Eigen::Vector3d corners[3] = {mesh.positions[a].cast<double>(), mesh.positions[b].cast<double>(),
                                          mesh.positions[c].cast<double>()};
      const Eigen::Vector3d centroid = (corners[0] + corners[1] + corners[2]) / 3;
      const Eigen::Vector3d normal = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
      const Eigen::Vector3d towards = centre - centroid;
      if (!(std::abs(normal.dot(towards)) >= min_cosine * normal.norm() * towards.norm())) continue;
      // The corners' projections: all in the image, and the face's area there.
      Eigen::Vector2d projected[3];
      bool inside = true;
      for (int i = 0; i < 3 && inside; ++i) {
        const std::optional<Eigen::Vector2d> pixel = view.camera->project(view.camera_from_world * corners[i], Channel::kGreen);
        inside = pixel.has_value();
        if (inside) projected[i] = *pixel;
      }
      if (!inside) continue;
      const Eigen::Vector2d e1 = projected[1] - projected[0], e2 = projected[2] - projected[0];
      const double area = 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
      if (!(area > 0)) continue;
      bool seen = seesPoint(view, caster, centroid, f, options.occlusion_tolerance_m);
      for (int i = 0; i < 3 && seen; ++i) {
        seen = seesPoint(view, caster, centroid + (2.0 / 3.0) * (corners[i] - centroid), f, options.occlusion_tolerance_m);
      }
      if (seen) seen_by[v].emplace_back(f, static_cast<float>(area));
    }
  }
  std::vector<std::vector<FaceView>> visible(mesh.faces.size());
  for (std::uint32_t v = 0; v < views.size(); ++v) {
    for (const auto& [face, area] : seen_by[v]) visible[face].push_back({v, area});
  }
  return visible;
}

}  // namespace hullmap
