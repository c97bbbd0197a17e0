// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "backend/landmark_track.h"
#include "backend/local_bundle_adjustment.h"
#include "features/stereo_features.h"

namespace hullmap {

// The bundle adjustment of a whole dive, after the loop closure (Triggs et
// al. 2000; ORB-SLAM's full bundle adjustment after its essential graph,
// Mur-Artal et al. 2015): every keyframe's pose and every landmark that was
// seen in more than its own keyframe, adjusted together on the pixel
// reprojection error of the keyframes' rigs (the exact refractive model,
// or the perspective approximation where tracking ran on it). The pose
// graph spreads a loop's correction over the path as rigid steps; the
// adjustment then lets each landmark's sightings, the sliding window's and
// the revisits', decide where the keyframes lie. Started from the pose
// graph's poses, which bring it within reach of the minimum.
//
// Sightings further than `max_error_px` off after a first solve are
// dropped (all of a landmark's where its own keyframe disagrees), and the
// rest solved again from the poses the keyframes came with. The gauge, for
// each solve: the first keyframe of the dive is fixed, and so is the first
// keyframe of every group that no landmark ties to an earlier one (a
// segment that no loop reached), so that each group keeps the frame its
// poses have; a keyframe that no landmark ties to another keeps its pose.
struct GlobalKeyframe {
  RigidTransform world_from_camera;  // left camera, as the loop closure left it
  const StereoFeatures* features = nullptr;  // its landmarks: points in its camera frame, pixels
  const StereoRig* rig = nullptr;            // its water's (and camera model's)
};

struct GlobalBundleAdjustmentOptions {
  double max_error_px = 3.0;
  BundleAdjustmentOptions adjustment = [] {
    BundleAdjustmentOptions whole_dive;
    whole_dive.max_iterations = 20;  // the window's 10 start nearer their minimum
    return whole_dive;
  }();
};

// Of the second solve, but for rms_before_px.
struct GlobalBundleAdjustmentSummary {
  int keyframes = 0;  // tied to another through a landmark (the gauges among them)
  int gauges = 0;     // keyframes held fixed: one per group of keyframes tied together
  int landmarks = 0, observations = 0;
  int observations_dropped = 0;
  double rms_before_px = 0, rms_after_px = 0;  // before the first solve, after the second
  bool converged = false;
  double seconds = 0;
};

// The keyframes' poses after the adjustment (as many as `keyframes`, in
// their order); a keyframe that shares no landmark with another keeps its
// pose. `tracks` may name one landmark (keyframe and feature) more than
// once: their sightings are merged. Every keyframe needs its features and
// its rig (std::invalid_argument otherwise).
std::vector<RigidTransform> adjustWholeDive(const std::vector<GlobalKeyframe>& keyframes,
                                            const std::vector<LandmarkTrack>& tracks,
                                            const GlobalBundleAdjustmentOptions& options = {},
                                            GlobalBundleAdjustmentSummary* summary = nullptr);

}  // namespace hullmap
