// SPDX-License-Identifier: GPL-3.0-or-later
#include "camera/paraxial_viewpoint.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hullmap {
namespace {

// The in-air angle of the near-axis rays that locate the paraxial
// viewpoint: small enough to be paraxial (the crossing moves by under
// 0.1 mm up to 5 degrees on the default rig), large enough to be well
// conditioned.
constexpr double kParaxialAngleRad = 2.0 * M_PI / 180;

// The water ray of the direction `in_air` (camera frame), unbounded by the image.
std::optional<Ray> waterRay(const RefractiveCamera& camera, const Eigen::Vector3d& in_air) {
  return camera.rayThroughPort(in_air.normalized(), Channel::kGreen);
}

}  // namespace

ParaxialViewpoint paraxialViewpoint(const RefractiveCamera& camera) {
  const Eigen::Vector3d& axis = camera.port().normal;
  // Two directions across the axis.
  const Eigen::Vector3d across = axis.unitOrthogonal(), across2 = axis.cross(across);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double focal = 0;
  int rays = 0;
  for (const Eigen::Vector3d& side : {across, Eigen::Vector3d(-across), across2, Eigen::Vector3d(-across2)}) {
    const Eigen::Vector3d in_air = std::cos(kParaxialAngleRad) * axis + std::sin(kParaxialAngleRad) * side;
    const std::optional<Ray> ray = waterRay(camera, in_air);
    if (!ray) continue;
    // The closest point of the axis {s axis} to the ray {o + u v}.
    const Eigen::Vector3d& o = ray->origin;
    const Eigen::Vector3d v = ray->direction.normalized();
    const double b = axis.dot(v), d = -axis.dot(o), e = -v.dot(o);
    const double denominator = 1 - b * b;
    if (!(denominator > 1e-12)) continue;
    centre += (b * e - d) / denominator * axis;
    // A pinhole with the lens' focal length would put this ray at
    // f tan(air angle) from the principal point; in water its angle is
    // smaller, and the focal length that keeps the pixel is larger.
    const double water_angle = std::acos(std::clamp(v.dot(axis), -1.0, 1.0));
    const Intrinsics& k = camera.lens().intrinsics();
    focal += 0.5 * (k.fx + k.fy) * std::tan(kParaxialAngleRad) / std::tan(water_angle);
    ++rays;
  }
  if (rays == 0) throw InputError("the paraxial viewpoint: no near-axis ray passes the port");
  return {centre / rays, focal / rays};
}


}  // namespace hullmap
