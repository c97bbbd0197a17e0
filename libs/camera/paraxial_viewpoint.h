// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Geometry>

#include "camera/refractive_camera.h"

namespace hullmap {

// The pinhole a flat-port camera is nearest to: the point its near-axis
// water rays pass through, and the focal length they imply.
struct ParaxialViewpoint {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // camera frame, m
  double focal_px = 0;
};

// Where a camera's near-axis water rays cross its axis, the port's normal
// through the lens centre (camera frame), and the focal length in water
// those rays imply: four rays round the axis, averaged. Behind a flat port
// the viewpoint lies a few millimetres behind the lens; in air (every index
// equal) it is the lens centre and the focal length the lens'.
// InputError where no near-axis ray passes the port.
ParaxialViewpoint paraxialViewpoint(const RefractiveCamera& camera);

}  // namespace hullmap
