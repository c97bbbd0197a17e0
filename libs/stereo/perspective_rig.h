// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "stereo/stereo_rig.h"

namespace hullmap {

// The perspective approximation as a rig, so that any stage built on a
// StereoRig (the stereo search, triangulation, visual odometry) runs on it
// unchanged and shows what the exact model is worth: each camera becomes
// the pinhole with OpenCV distortion fitted (camera/perspective_
// approximation.h) to what its exact model's green channel sees on the
// plane z = fit_distance_m, behind a port that bends nothing (air, port
// and water all of index 1), and the rig keeps the exact extrinsics, as a
// stereo calibration in water would find them near that distance. All
// three channels see through the green channel's pinhole: the
// approximation has no dispersion.
StereoRig perspectiveRig(const StereoRig& exact, double fit_distance_m);

}  // namespace hullmap
