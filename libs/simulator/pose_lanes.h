// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>

#include "core/lanes.h"

namespace hullmap {

// A camera's pose per lane, as the rows of its rotation matrix and its
// translation, to move rays side by side from the camera frame into the
// world (or back, for the inverse pose).
struct PoseLanes {
  LaneVector3 rows[3], translation;

  // The same pose in every lane.
  static PoseLanes uniform(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position) {
    PoseLanes pose;
    for (int lane = 0; lane < kLanes; ++lane) pose.setLane(lane, rotation, position);
    return pose;
  }
  void setLane(int lane, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& position) {
    for (int r = 0; r < 3; ++r) {
      rows[r].x[lane] = rotation(r, 0);
      rows[r].y[lane] = rotation(r, 1);
      rows[r].z[lane] = rotation(r, 2);
    }
    translation.x[lane] = position.x();
    translation.y[lane] = position.y();
    translation.z[lane] = position.z();
  }
  LaneVector3 rotate(const LaneVector3& v) const { return {rows[0].dot(v), rows[1].dot(v), rows[2].dot(v)}; }
  LaneVector3 operator*(const LaneVector3& point) const { return rotate(point) + translation; }
  LaneVector3 opticalAxis() const { return {rows[0].z, rows[1].z, rows[2].z}; }
};

}  // namespace hullmap
