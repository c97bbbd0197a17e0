// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "stereo/stereo_rig.h"

namespace hullmap::testing_support {

// A small lawn-mower survey of a plate: `per_leg` keyframes out along x,
// 5 cm apart, and as many back 12 cm to the side, so that the way back
// sees the way out's landmarks again (a loop at every keyframe of it).
inline std::vector<RigidTransform> lawnMowerPoses(int per_leg) {
  std::vector<RigidTransform> poses;
  for (int i = 0; i < 2 * per_leg; ++i) {
    RigidTransform pose;
    pose.translation = i < per_leg ? Eigen::Vector3d(0.05 * i, 0, 0)
                                   : Eigen::Vector3d(0.05 * (2 * per_leg - 1 - i), 0.12, 0);
    poses.push_back(pose);
  }
  return poses;
}

// Odometry of `truth` that turns a little too far (0.2 degrees about the
// optical axis) at every step: the way back has drifted.
inline std::vector<RigidTransform> turningTooFarAtEveryStep(const std::vector<RigidTransform>& truth) {
  std::vector<RigidTransform> odometry{truth[0]};
  const Eigen::Quaterniond bias(Eigen::AngleAxisd(0.2 * M_PI / 180, Eigen::Vector3d::UnitZ()));
  for (size_t k = 1; k < truth.size(); ++k) {
    RigidTransform step = truth[k - 1].inverse() * truth[k];
    step.rotation = bias * step.rotation;
    odometry.push_back(odometry.back() * step);
  }
  return odometry;
}

}  // namespace hullmap::testing_support
