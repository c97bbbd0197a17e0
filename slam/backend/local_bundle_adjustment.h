// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <vector>

#include "stereo/stereo_rig.h"

namespace hullmap {

// Bundle adjustment of keyframes (a sliding window's few, or a whole
// dive's) and the landmarks they share, in Ceres, on the rig's pixel
// reprojection error, the exact refractive one (Triggs et al.
// 2000; the thesis' chapter 12 for the refractive observation model): every
// keyframe's pose and every landmark's world point are moved together so
// that each landmark lands where it was seen, in the left and the right
// image of each keyframe that saw it. The stereo rig fixes the scale; the
// keyframes marked fixed fix the frame (the gauge).
struct BundleObservation {
  int keyframe = 0;  // index into the problem's keyframes
  int side = 0;      // 0: left image, 1: right
  Eigen::Vector2d pixel;
  // Set by adjustBundle: the pixel error with the adjusted pose and point;
  // nothing where the point cannot be projected.
  std::optional<double> error_after_px;
};

// Whether an observation lies within `max_px` of its point after the
// adjustment (and could be projected at all).
inline bool agreesWithin(const BundleObservation& o, double max_px) {
  return o.error_after_px && *o.error_after_px <= max_px;
}

struct BundleLandmark {
  Eigen::Vector3d world;  // metres
  std::vector<BundleObservation> observations;
};

struct BundleKeyframe {
  RigidTransform world_from_camera;  // left camera
  bool fixed = false;
  const StereoRig* rig = nullptr;  // its water's, where the keyframes differ; unset: the problem's
};

struct BundleAdjustmentOptions {
  double huber_px = 1.0;  // robust loss: a wrong sighting pulls with a constant force beyond this
  int max_iterations = 10;
  int threads = 2;
};

struct BundleAdjustmentSummary {
  int landmarks = 0, observations = 0;
  double rms_before_px = 0, rms_after_px = 0;
  bool converged = false;
  double seconds = 0;  // with the search for the sightings, where a caller adds it
};

// Refines `keyframes` and `landmarks` in place, and gives each
// observation its error afterwards. Observations whose point cannot be
// projected at the start are left out of the adjustment. `rig` serves the
// keyframes without one of their own.
BundleAdjustmentSummary adjustBundle(std::vector<BundleKeyframe>& keyframes, std::vector<BundleLandmark>& landmarks,
                                     const StereoRig& rig, const BundleAdjustmentOptions& options = {});

}  // namespace hullmap
