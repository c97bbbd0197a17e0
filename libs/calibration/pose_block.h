// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "stereo/stereo_rig.h"

namespace hullmap {

// A rigid transform as a Ceres parameter block: the rotation vector
// (angle-axis, radians), then the translation.
inline std::array<double, 6> poseBlock(const RigidTransform& transform) {
  const Eigen::AngleAxisd angle_axis(transform.rotation);
  const Eigen::Vector3d rotation = angle_axis.angle() * angle_axis.axis();
  return {rotation.x(), rotation.y(), rotation.z(), transform.translation.x(), transform.translation.y(),
          transform.translation.z()};
}

inline RigidTransform transformOf(const std::array<double, 6>& block) {
  const Eigen::Vector3d rotation(block[0], block[1], block[2]);
  const double angle = rotation.norm();
  RigidTransform transform;
  transform.rotation = angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation / angle))
                                 : Eigen::Quaterniond::Identity();
  transform.translation = Eigen::Vector3d(block[3], block[4], block[5]);
  return transform;
}

}  // namespace hullmap
