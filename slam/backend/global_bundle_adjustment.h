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
// seen in more than its own keyframe, adjusted together on the exact
// refractive pixel reprojection error. The pose graph spreads a loop's
// correction over the path as rigid steps; the adjustment then lets each
// landmark's sightings, the sliding window's and the revisits', decide
// where the keyframes lie. Started from the pose graph's poses, which
// bring it within reach of the minimum.
//
// The gauge: the first keyframe of the dive is fixed, and so is the first
// keyframe of every group that no landmark ties to an earlier one (a
// segment that no loop reached), so that each group keeps the frame its
// poses have. Sightings further than `max_error_px` off after the first
// solve are dropped (all of a landmark's where its own keyframe
// disagrees), and the rest solved again.
struct GlobalKeyframe {
  RigidTransform world_from_camera;  // left camera, as the loop closure left it
  const StereoFeatures* features = nullptr;  // its landmarks: points in its camera frame, pixels
  const StereoRig* rig = nullptr;            // its water's
};

struct GlobalBundleAdjustmentOptions {
  double max_error_px = 3.0;
  BundleAdjustmentOptions adjustment{1.0, 20, 2};
};

struct GlobalBundleAdjustmentSummary {
  int keyframes = 0;  // adjusted (seen with another through a landmark)
  int gauges = 0;     // keyframes held fixed: one per group of keyframes tied together
  int landmarks = 0, observations = 0;  // of the second solve
  int observations_dropped = 0;
  double rms_before_px = 0, rms_after_px = 0;  // before the first solve, after the second
  bool converged = false;
  double seconds = 0;
};

// The keyframes' poses after the adjustment (as many as `keyframes`, in
// their order); a keyframe that shares no landmark with another keeps its
// pose. `tracks` may name one landmark (keyframe and feature) more than
// once: their sightings are merged.
std::vector<RigidTransform> adjustWholeDive(const std::vector<GlobalKeyframe>& keyframes,
                                            const std::vector<LandmarkTrack>& tracks,
                                            const GlobalBundleAdjustmentOptions& options = {},
                                            GlobalBundleAdjustmentSummary* summary = nullptr);

}  // namespace hullmap
