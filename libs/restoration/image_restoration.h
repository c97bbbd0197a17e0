// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "camera/refractive_camera.h"
#include "geometry/mesh_ray_caster.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// Image restoration for a flat-port camera (after the thesis' chapter 10):
// the port refracts each wavelength by its own amount, so red, green and
// blue of one pixel see different points (lateral chromatic aberration,
// growing towards the corners), and its distortion depends on the
// distance of what is seen, so no fixed remap undoes it. Both are undone
// exactly once the surface each pixel sees is known (surface_in_view.h).

// The raw BGR image with its red and blue channels resampled where each
// channel's own exact projection of the green channel's surface point
// lands: every pixel's three channels then show one point. Pixels whose
// surface is unknown (NaN) or whose red or blue projection leaves the
// image keep their raw values; `corrected` (optional) counts the others.
cv::Mat3b withoutChromaticAberration(const cv::Mat3b& raw, const CameraModel& camera, const cv::Mat3f& surface,
                                     long* corrected = nullptr);

// A pinhole in water at the camera's paraxial viewpoint, with the
// camera's axes: what a reviewer would want the camera to have been. Its
// image has the raw image's size; its focal length and principal point
// put the midpoints of the raw image's edges at its own edges (along the
// tighter axis) or equally far inside them (along the other).
struct VirtualPinhole {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // camera frame, m (a few mm behind the lens)
  double focal_px = 0;
  Eigen::Vector2d principal_point = Eigen::Vector2d::Zero();
  ImageSize size;
};
VirtualPinhole virtualPinholeOf(const RefractiveCamera& camera);

// The image the virtual pinhole would have taken: each of its pixels'
// rays from its centre meets the mesh (placed by `world_from_camera`),
// and each channel is sampled from the raw image where that channel's own
// exact projection of the point lands, so that the image is free of both
// the port's distortion (straight welds are straight at every distance)
// and its chromatic aberration. BGRA: alpha 0 where the ray meets no
// surface or the raw image does not see the point.
cv::Mat4b distortionFreeImage(const cv::Mat3b& raw, const CameraModel& camera, const VirtualPinhole& pinhole,
                              const RigidTransform& world_from_camera, const MeshRayCaster& mesh);

}  // namespace hullmap
