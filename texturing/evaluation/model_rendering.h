// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>

#include "camera/pixel_rays.h"
#include "atlas/welded_model.h"
#include "geometry/mesh_ray_caster.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// A textured model as a camera would see it.
struct RenderedModel {
  cv::Mat3b colour;   // BGR, black where not covered
  cv::Mat1b covered;  // 255 where the pixel sees a textured face
  cv::Mat3f surface;  // the point each pixel sees, camera frame, metres; NaN where none
  cv::Mat1i face;     // the welded face it lies on; -1 where none
};

// Each pixel's green ray in water (exact refractive back projection) cast
// against the model (`caster` built on welded.mesh), placed by
// `world_from_camera`; where it meets a textured face, the page's colour
// at the point's texture coordinates. The texture holds each channel's
// colour of a surface point, so the rendering is what an image free of
// chromatic aberration shows (image_restoration.h). On every core.
RenderedModel renderModel(const TexturedMesh& model, const WeldedModel& welded, const MeshRayCaster& caster,
                          const PixelRays& green_rays, const RigidTransform& world_from_camera);

}  // namespace hullmap
