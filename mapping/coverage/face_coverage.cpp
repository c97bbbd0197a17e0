// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/face_coverage.h"

#include <algorithm>

namespace hullmap {
namespace {

// The angle between a face's unit normal (either side) and the water ray
// through which `view` sees `point`; NaN where the point does not project.
double viewingAngle(const FrameView& view, const Eigen::Vector3d& point, const Eigen::Vector3d& normal) {
  const std::optional<Eigen::Vector2d> pixel = view.camera->project(view.camera_from_world * point, Channel::kGreen);
  const std::optional<Ray> ray = pixel ? view.camera->backproject(*pixel, Channel::kGreen) : std::nullopt;
  if (!ray) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d direction = (view.world_from_camera.rotation * ray->direction).normalized();
  return std::acos(std::min(1.0, std::abs(direction.dot(normal))));
}

}  // namespace

std::vector<FaceCoverage> faceCoverage(const TriangleMesh& mesh, const std::vector<FrameView>& views,
                                       const std::vector<double>& view_time_s,
                                       const std::vector<std::vector<FaceView>>& visible,
                                       const CoverageThresholds& thresholds) {
  const std::vector<double> areas = mesh.faceAreas();
  std::vector<FaceCoverage> coverage(mesh.faces.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (long f = 0; f < static_cast<long>(mesh.faces.size()); ++f) {
    if (visible[f].empty() || !(areas[f] > 0)) continue;
    const auto& [a, b, c] = mesh.faces[f];
    const Eigen::Vector3d corners[3] = {mesh.positions[a].cast<double>(), mesh.positions[b].cast<double>(),
                                        mesh.positions[c].cast<double>()};
    const Eigen::Vector3d centroid = (corners[0] + corners[1] + corners[2]) / 3;
    const Eigen::Vector3d normal = (corners[1] - corners[0]).cross(corners[2] - corners[0]).normalized();
    FaceCoverage& face = coverage[f];
    for (const FaceView& seen : visible[f]) {
      const FrameView& view = views[seen.view];
      const double gsd = std::sqrt(areas[f] / seen.projected_area_px2);
      const double angle = viewingAngle(view, centroid, normal);
      const double time = view_time_s[seen.view];
      ++face.views;
      if (!(face.first_seen_s <= time)) face.first_seen_s = time;
      if (gsd < face.best_gsd_m) {
        face.best_gsd_m = static_cast<float>(gsd);
        face.distance_m = static_cast<float>((centroid - view.world_from_camera.translation).norm());
      }
      if (angle < face.best_angle_rad) face.best_angle_rad = static_cast<float>(angle);
      if (gsd <= thresholds.gsd_m && angle <= thresholds.max_angle_rad) {
        ++face.views_well;
        if (!(face.first_seen_well_s <= time)) face.first_seen_well_s = time;
      }
    }
  }
  return coverage;
}

}  // namespace hullmap
