// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Geometry>

#include "camera/camera_model.h"
#include "camera/refractive_camera.h"

namespace hullmap {

// A rigid transform named by what it maps: b_from_a takes coordinates in
// frame a to coordinates in frame b.
struct RigidTransform {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
    return rotation * point + translation;
  }
  RigidTransform operator*(const RigidTransform& other) const {
    return {rotation * other.rotation, rotation * other.translation + translation};
  }
  RigidTransform inverse() const {
    const Eigen::Quaterniond inverse_rotation = rotation.conjugate();
    return {inverse_rotation, -(inverse_rotation * translation)};
  }
};

// Two refractive cameras on one rig. The rig frame is the left camera's
// frame; right_from_left maps left-camera coordinates to right-camera ones.
struct StereoRig {
  RefractiveCamera left;
  RefractiveCamera right;
  RigidTransform right_from_left;

  double baselineM() const { return right_from_left.translation.norm(); }
  // The camera of a side (0: left, 1: right), and a point of the left
  // camera's frame in that camera's frame.
  const RefractiveCamera& camera(int side) const { return side == 0 ? left : right; }
  Eigen::Vector3d inCamera(int side, const Eigen::Vector3d& in_left) const {
    return side == 0 ? in_left : right_from_left * in_left;
  }
};

}  // namespace hullmap
