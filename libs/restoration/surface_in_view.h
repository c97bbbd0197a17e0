// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>

#include "camera/pixel_rays.h"
#include "geometry/mesh_ray_caster.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// The surface each pixel sees: where its green ray in water (exact
// refractive back projection) first meets the mesh, in the camera frame,
// metres; NaN where it meets none. The mesh is in the world frame, placed
// by `world_from_camera`. On every core.
cv::Mat3f surfaceInView(const PixelRays& green_rays, const RigidTransform& world_from_camera,
                        const MeshRayCaster& mesh);

}  // namespace hullmap
