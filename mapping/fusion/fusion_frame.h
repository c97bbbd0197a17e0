// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "camera/refractive_camera.h"
#include "camera/pixel_rays.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// One frame as fusion sees it: the left camera's depth and confidence maps,
// its image, its pose and its camera in the frame's own water.
struct FusionFrame {
  RigidTransform world_from_camera;
  RigidTransform camera_from_world;
  std::shared_ptr<const RefractiveCamera> camera;  // the left camera, in this frame's water
  std::shared_ptr<const PixelRays> rays;           // its green rays
  cv::Mat1f depth;       // z in the camera frame, m; 0 or NaN: none
  cv::Mat1f confidence;  // 0 to 1
  cv::Mat3b colour;      // 8-bit BGR, raw image geometry (grey images as three equal channels)

  bool hasDepth(int u, int v) const { return depth(v, u) > 0; }
  // The camera-frame point of a pixel with depth; nullopt where it has none.
  std::optional<Eigen::Vector3f> cameraPoint(int u, int v) const;
  // The surface normal at a pixel with depth (camera frame, unit, towards
  // the camera), from the depth smoothed over its neighbourhood
  // (smoothDepthForNormals), `normal_radius_px` away on either side. A
  // single pixel's neighbours are too close (1 mm at 0.6 m) for the
  // matcher's depth noise, which would tilt the normal by tens of degrees.
  // nullopt where the smoothed depth has holes there.
  std::optional<Eigen::Vector3f> cameraNormal(int u, int v) const;

  cv::Mat1f smooth_depth;  // smoothDepthForNormals
  int normal_radius_px = 0;
};

// Fills frame.smooth_depth: the mean of the valid depths in the
// (2 radius + 1)^2 window round each pixel (a normalised box filter, so
// that holes do not pull it towards 0), where at least a quarter of the
// window has depth; 0 elsewhere.
void smoothDepthForNormals(FusionFrame& frame, int radius_px);

// The world box holding a frame's points (every `step`-th pixel's in
// both directions); empty where it has none.
Eigen::AlignedBox3f worldFootprint(const FusionFrame& frame, int step);

}  // namespace hullmap
