// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Geometry>

#include "stereo/stereo_rig.h"

namespace hullmap {

// A small rigid motion applied on the left, Exp(omega, v) * transform: the
// rotation by the angle-axis vector omega, then the shift v. The update a
// Gauss-Newton or bundle adjustment step takes on a pose.
inline RigidTransform updatedOnTheLeft(const RigidTransform& transform, const Eigen::Vector3d& omega,
                                       const Eigen::Vector3d& v) {
  const double angle = omega.norm();
  const Eigen::Quaterniond turn =
      angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, omega / angle)) : Eigen::Quaterniond::Identity();
  RigidTransform result;
  result.rotation = (turn * transform.rotation).normalized();
  result.translation = turn * transform.translation + v;
  return result;
}

}  // namespace hullmap
