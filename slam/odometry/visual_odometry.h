// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "backend/keyframe_window.h"
#include "odometry/motion_estimation.h"

namespace hullmap {

// Stereo visual odometry over keyframes: each frame's motion is found
// against the latest keyframe (so that a rig hovering over one plate does
// not add up the noise of every frame), and a frame becomes the next
// keyframe when it shares too few landmarks with the present one.
//
// A frame that matches neither the keyframe nor the frame before it is
// lost: its pose is predicted from the last motion and flagged, never
// passed off as measured. The next frame that matches the keyframe again
// is relocalised; where none does, tracking starts a new segment from
// the predicted pose, and every pose of that segment carries its number,
// since its offset from the ones before is only as good as the prediction.
// Interpolated: lost at the time, its pose interpolated afterwards between
// measured frames either side (odometry/lost_frames.h).
enum class TrackingStatus { kTracked, kRelocalised, kLost, kInterpolated };
std::string trackingStatusName(TrackingStatus status);

struct VisualOdometryOptions {
  MotionEstimationOptions motion;
  // A new keyframe once the inliers against the present one fall below
  // this share of those of the first frame tracked against it, or below
  // this many.
  double keyframe_overlap = 0.5;
  int keyframe_min_inliers = 30;
  // Lost frames in a row after which tracking gives up on the keyframe
  // and starts a new segment (on the first one after them with at least
  // keyframe_min_inliers landmarks).
  int frames_lost_before_new_segment = 3;
  // The local bundle adjustment over the latest keyframes, run whenever a
  // keyframe is added (window.keyframes below 2: none).
  KeyframeWindowOptions window;
};

struct TrackedFrame {
  RigidTransform world_from_camera;  // left camera
  TrackingStatus status = TrackingStatus::kTracked;
  int segment = 0;
  bool keyframe = false;
  int landmarks = 0;          // stereo features of the frame
  int matches = 0, inliers = 0;
  double rms_px = 0;
  // Of the local bundle adjustment, where the frame became a keyframe.
  std::optional<BundleAdjustmentSummary> adjustment;
};

class VisualOdometry {
 public:
  explicit VisualOdometry(const VisualOdometryOptions& options,
                          const RigidTransform& world_from_first = RigidTransform{});

  // The next frame's pose as tracking found it; `rig` with that frame's
  // water. `features` are kept while it is the keyframe or the frame before
  // the next.
  TrackedFrame track(StereoFeatures features, const StereoRig& rig);
  // Every frame's pose so far, with the keyframes as the bundle adjustment
  // left them: each frame moves with the keyframe it was tracked from.
  std::vector<RigidTransform> framePoses() const;

  struct Keyframe {
    int frame;
    RigidTransform world_from_camera;
    StereoFeatures features;
    int first_inliers = 0;  // of the first frame tracked against it; 0 before
  };
  // The keyframes so far, the latest last (their landmarks: the sparse map;
  // only the latest keeps its images).
  const std::vector<Keyframe>& keyframes() const { return keyframes_; }
  // The landmarks the local bundle adjustment followed across keyframes,
  // with their sightings (`keyframe`: an index into keyframes()).
  std::vector<LandmarkTrack> landmarkTracks() const { return window_.tracks(); }
  // Gives the keyframes new poses (one each, in their order: a loop
  // closure's, the global bundle adjustment's); every frame moves with its keyframe.
  void moveKeyframes(const std::vector<RigidTransform>& world_from_camera);

 private:
  VisualOdometryOptions options_;
  RigidTransform world_from_first_;
  // Each frame's pose relative to a keyframe (an index into keyframes_).
  struct FrameReference {
    size_t keyframe;
    RigidTransform keyframe_from_frame;
  };
  std::vector<Keyframe> keyframes_;
  std::vector<FrameReference> frames_;
  KeyframeWindow window_;
  std::optional<Keyframe> previous_;   // the last frame, when it is not the keyframe
  RigidTransform last_pose_, last_motion_;  // world_from_camera of the last frame, and its motion from the one before
  int frame_ = 0, segment_ = 0, lost_in_a_row_ = 0;
};

}  // namespace hullmap
