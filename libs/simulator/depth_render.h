// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>

#include "camera/refractive_camera.h"
#include "simulator/scene.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// The ground-truth depth map of a camera at a pose: for every pixel centre,
// the camera-frame z (metres) of the first surface its ray in water meets,
// traced exactly through the port (green channel); 0 where the ray sees
// nothing. float32, rows in parallel.
cv::Mat1f renderDepth(const Scene& scene, const RefractiveCamera& camera, const RigidTransform& world_from_camera);

}  // namespace hullmap
