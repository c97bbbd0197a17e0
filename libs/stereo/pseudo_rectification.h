// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "stereo/stereo_rig.h"

namespace hullmap {

// Pseudo-rectified images of a refractive stereo rig (after the thesis'
// chapter 11). Behind a flat port the rays in water meet no single centre,
// so no remap makes every epipolar curve a row at every distance. A
// pseudo-rectified image is what a pair of virtual pinhole cameras,
// rectified the usual way (same rotation, same intrinsics, centres on a
// line along the new x), would see of the scene if it lay at one reference
// distance: each pseudo-rectified pixel is the exact refractive projection
// of its virtual ray's point at that distance. Its epipolar curves are
// rows at the reference distance and bend away from them by a small
// amount elsewhere (epipolar_curves.h models that bend).
//
// Two choices keep the bend small over the working range:
// - each virtual centre sits where the camera's near-axis water rays
//   cross its axis (the port's normal through the lens centre), the
//   paraxial viewpoint, a few millimetres behind the lens;
// - the reference distance is the harmonic midpoint of the working range,
//   since the bend grows with |1/z - 1/z_reference|.
// The virtual focal length is scaled so that the raw images' edges reach
// the pseudo-rectified image's edges.
//
// Both directions are exact: pseudo -> raw projects the virtual ray's
// point at the reference distance through the exact model; raw -> pseudo
// intersects the pixel's exact water ray with the reference plane and
// projects it with the virtual pinhole.
struct PseudoRectificationOptions {
  double nearest_m = 0.3;  // the working range, m from the cameras
  double farthest_m = 3.0;
};

class PseudoRectification {
 public:
  enum class Side { kLeft, kRight };

  // Throws InputError when the rig cannot be rectified (cameras at the same
  // place, or the paraxial viewpoint not found).
  explicit PseudoRectification(const StereoRig& rig, const PseudoRectificationOptions& options = {});

  const StereoRig& rig() const { return rig_; }
  const ImageSize& imageSize() const { return size_; }
  // The virtual pinhole: fx = fy = focal, principal point (cx, cy).
  double focalPx() const { return focal_px_; }
  Eigen::Vector2d principalPoint() const { return principal_point_; }
  double referenceDistanceM() const { return reference_m_; }
  // Whether the ports bend the green rays the pair is rectified in (some
  // index of either camera differs from the others). Where they do not (a
  // rig in air), this is an ordinary rectification and its epipolar lines
  // are rows at every distance.
  bool refracts() const;
  double nearestM() const { return options_.nearest_m; }
  double farthestM() const { return options_.farthest_m; }
  // The virtual baseline, m: the right virtual centre lies at (b, 0, 0) in
  // the rectified frame of the left one.
  double baselineM() const { return baseline_m_; }
  // rectified_from_left: the common rotation, with the left virtual centre as origin.
  const RigidTransform& rectifiedFromLeft() const { return rectified_from_left_; }
  // The virtual centre of a camera, in that camera's frame.
  Eigen::Vector3d virtualCentre(Side side) const;

  // The raw pixel a pseudo-rectified pixel shows (in the given colour), or
  // nothing where no ray reaches it; raw pixels may lie outside the image.
  std::optional<Eigen::Vector2d> rawFromPseudo(Side side, const Eigen::Vector2d& pseudo, Channel channel) const;
  // The pseudo-rectified pixel of a raw one, or nothing where its ray does
  // not reach the reference plane.
  std::optional<Eigen::Vector2d> pseudoFromRaw(Side side, const Eigen::Vector2d& raw, Channel channel) const;

  // The remap tables of cv::remap (CV_32FC1, the size of the raw images;
  // -1 where nothing is seen) for one side and colour: lens distortion,
  // refraction at the reference distance and rectification in one map.
  // Built in parallel.
  std::pair<cv::Mat, cv::Mat> remapTables(Side side, Channel channel) const;

  // The water ray of a raw pixel, whether or not it lies inside the image
  // (camera frame); nothing where the pixel's ray does not pass the port.
  std::optional<Ray> rawWaterRay(Side side, const Eigen::Vector2d& raw, Channel channel) const;

  // A camera's frame from the rectified frame of its own virtual centre.
  const RigidTransform& cameraFromRectified(Side side) const;
  const RefractiveCamera& camera(Side side) const { return side == Side::kLeft ? rig_.left : rig_.right; }

 private:
  // Where a raw pixel's water ray meets the reference plane, in the
  // rectified frame of its virtual centre, divided by the reference distance.
  std::optional<Eigen::Vector2d> onReferencePlane(Side side, const Eigen::Vector2d& raw, Channel channel) const;

  StereoRig rig_;
  PseudoRectificationOptions options_;
  ImageSize size_;
  double focal_px_ = 0;
  Eigen::Vector2d principal_point_;
  double reference_m_ = 0;
  double baseline_m_ = 0;
  Eigen::Vector3d left_centre_, right_centre_;  // virtual centres, each in its camera's frame
  RigidTransform rectified_from_left_;          // origin at the left virtual centre
  // cameraFromRectified and its inverse per side (left, right), worked out
  // once: every pixel of the remap tables needs them.
  RigidTransform camera_from_rectified_[2], rectified_from_camera_[2];
};

}  // namespace hullmap
