// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "backend/landmark_track.h"
#include "backend/local_bundle_adjustment.h"
#include "features/stereo_features.h"
#include "odometry/patch_alignment.h"

namespace hullmap {

// Loop closures: pairs of keyframes far apart in the dive that see the
// same plates (a lawn-mower survey's next transect passes along the last
// one), found for each keyframe in three steps:
//  1. candidates: the earlier keyframes whose landmarks lie near the later
//     one's, by the poses they have now, within what the odometry may have
//     drifted over the path between them, and that look the same way; the
//     nearest are verified first.
//  2. the drift's correction: where the present poses put the earlier
//     landmarks in the later images is off by the drift, alike for
//     neighbouring landmarks; a few large windows of the earlier image,
//     searched for around there (normalised cross-correlation), agree on an
//     affine map from predicted to found pixels.
//  3. geometric verification: every earlier landmark's 13 x 13 windows
//     found again in both later images (patch alignment from the
//     corrected prediction), and the two keyframes and those landmarks adjusted
//     together on the exact refractive reprojection error (backend/
//     local_bundle_adjustment.h); a closure needs enough landmarks within
//     a pixel or two, and a motion the odometry's drift can explain.
// Why not descriptors, as bag-of-words place recognition has it: on the
// survey dive the ORB corners of the same plate seen from the next
// transect (27 cm to the side, the lights moved with the rig) differ by 64
// to 128 bits, as unrelated corners do, so no descriptor match survives;
// the windows, compared with a gain and an offset, still correlate.
// Closed one keyframe after the other (backend/loop_closure.h), the poses a
// keyframe is matched with have had the loops before it closed, so the
// drift stays within the search however long the dive.
struct LoopDetectionOptions {
  // Keyframes in between for a pair to count as a loop, not as neighbours
  // the sliding window already ties together.
  int min_keyframe_gap = 10;
  // How far apart (m) the two keyframes' landmark centroids may lie: about
  // half the view's footprint at the working distance, plus the
  // odometry's possible drift as a share of the path between them (the
  // demo and survey dives drift 0.2 to 0.4 % over a metre; 2 % leaves room
  // for a rough stretch).
  double footprint_m = 0.35;
  double drift_share_of_path = 0.02;
  double max_view_angle_deg = 30;  // between the optical axes
  int verified_per_keyframe = 3;   // the nearest candidates
  int cell_px = 32;                // one landmark per cell looked for
  // The drift's correction of the predictions: this many windows of this
  // size, searched for this far around their predicted pixels; of those
  // found (correlating at least so well), at least this many and this
  // share agreeing on one affine map within 2 px.
  int correction_windows = 48;
  int correction_window_px = 31;
  int correction_search_px = 32;
  double correction_min_correlation = 0.6;
  int correction_min_agreeing = 6;
  double correction_min_agreeing_share = 0.5;
  PatchAlignmentOptions alignment;
  BundleAdjustmentOptions adjustment;
  double max_error_px = 2.0;  // a sighting further off after the adjustment is dropped
  int min_landmarks = 40;     // seen in both later images, within max_error_px
};

// What the loop detection needs of a keyframe: its landmarks and its pose.
struct LoopKeyframe {
  RigidTransform world_from_camera;
  const StereoFeatures* features = nullptr;
  const StereoRig* rig = nullptr;  // its water's
};

// A keyframe's images as its features' windows were compared in
// (matchingChannel; left, right): read again when a loop needs them, since
// keeping every keyframe's would hold gigabytes.
using KeyframeImages = std::function<std::array<cv::Mat1f, 2>(int keyframe)>;

struct LoopClosure {
  int earlier = 0, later = 0;         // keyframe indices
  RigidTransform earlier_from_later;  // as the adjustment measured it
  int landmarks = 0;                  // that tie them
  double rms_px = 0;
  // Those landmarks (the earlier keyframe's) and where the later images
  // saw them, within max_error_px of the adjustment: for the global
  // bundle adjustment.
  std::vector<LandmarkTrack> tracks;
};

struct LoopDetectionSummary {
  int candidates = 0, verified = 0;  // pairs near enough; pairs whose images were compared
  double seconds = 0;
};

// The loop closures of keyframe `later` with the keyframes before it, by
// the poses `keyframes` have now; `tally` adds up the work done.
std::vector<LoopClosure> loopsOf(const std::vector<LoopKeyframe>& keyframes, int later, const KeyframeImages& images,
                                 const LoopDetectionOptions& options, LoopDetectionSummary& tally);

}  // namespace hullmap
