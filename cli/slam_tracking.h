// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "dataset/loaded_dive.h"
#include "backend/ekf_slam.h"
#include "backend/global_bundle_adjustment.h"
#include "backend/loop_closure.h"
#include "odometry/visual_odometry.h"

namespace hullmap::cli {

enum class SlamModel { kRefractive, kPerspective };
std::string slamModelName(SlamModel model);

// What turns the landmarks into poses: the keyframe visual odometry with
// its local bundle adjustment (and, optionally, loop closure), or the
// thesis' EKF-SLAM (backend/ekf_slam.h).
enum class SlamBackend { kBundleAdjustment, kEkf };
std::string slamBackendName(SlamBackend backend);

struct SlamTrackingOptions {
  double min_depth_m = 0.3, max_depth_m = 3.0;
  SlamModel model = SlamModel::kRefractive;
  // Where the perspective approximation is fitted; 0: the working range's
  // reference distance (its harmonic mean), as the stereo benchmark does.
  double perspective_fit_m = 0;
  StereoFeatureOptions features;
  SlamBackend backend = SlamBackend::kBundleAdjustment;
  VisualOdometryOptions odometry;
  EkfSlamOptions ekf;
  // See --loop-closure: on for the keyframe back end, which the EKF does
  // not have; asked for by name with the EKF, refused.
  bool close_loops = true;
  bool close_loops_asked = false;
  LoopClosureOptions loops;
  bool adjust_whole_dive = true;  // after the loop closure; see --global-adjustment and closeLoopsAndAdjust
  GlobalBundleAdjustmentOptions global_adjustment;
};

// The options of the tracking, as `hullmap slam` and `hullmap bench slam`
// both take them: the depth range, the camera model and where the
// perspective one is fitted, the back end and its settings.
void addSlamTrackingOptions(CLI::App& command, SlamTrackingOptions& options);

// What `hullmap slam` does with each frame, and `hullmap bench slam`
// times: the stereo features found with the frame's camera model, then
// tracked by the back end.
class SlamTracking {
 public:
  // Throws InputError for an impossible depth range.
  SlamTracking(const LoadedDive& loaded, const SlamTrackingOptions& options);
  ~SlamTracking();

  struct Step {
    TrackedFrame tracked;
    int corners = 0;
    double features_s = 0, odometry_s = 0;  // the back end's (with the bundle adjustment)
    // EKF back end only: the landmarks in its state after the frame, and
    // whether the odometry placed the pose before the association.
    int ekf_state_landmarks = 0;
    bool placed_by_odometry = false;
  };
  // Frame `frame` of the dive (its images as readColourImage gives them), in order.
  Step track(size_t frame, const cv::Mat3b& left, const cv::Mat3b& right);

  // After the last frame: closes the loops between the keyframes
  // (backend/loop_closure.h; their images read again from `loaded`) and
  // moves them, and their frames, to where the pose graph puts them; then
  // adjusts every keyframe and landmark together
  // (backend/global_bundle_adjustment.h), where the sliding window's
  // sightings tie the keyframes along the path (without them the revisits
  // alone would pull each later keyframe off its neighbours). Nothing
  // with --loop-closure false or the EKF; no global adjustment with
  // --global-adjustment false or --window-keyframes below 2.
  // `segment_of_frame`: each frame's segment, as tracking gave it.
  struct WholeDive {
    LoopClosureSummary loops;
    std::optional<GlobalBundleAdjustmentSummary> global_adjustment;  // where it ran
  };
  WholeDive closeLoopsAndAdjust(const LoadedDive& loaded, const std::vector<int>& segment_of_frame);

  // Every frame's pose so far, as the back end (and the loop closure) left them.
  std::vector<RigidTransform> framePoses() const;
  // The keyframes' frame numbers and poses (EKF: the frames that brought
  // landmarks into its map).
  std::vector<std::pair<int, RigidTransform>> keyframes() const;
  // The sparse map: every landmark's world point, with the frame it was found in.
  std::vector<EkfSlam::MapPoint> map() const;
  double perspectiveFitM() const { return fit_m_; }

 private:
  struct RunSearch;
  const RunSearch& searchOf(size_t frame);

  SlamTrackingOptions options_;
  LoadedDive::FrameRigs rigs_;
  double fit_m_ = 0;
  std::unique_ptr<RunSearch> present_;
  size_t present_run_ = 0;
  // The camera model of each run of frames met so far (the exact rig, or
  // its perspective approximation), for the loop closures between them.
  std::map<size_t, std::shared_ptr<const StereoRig>> model_rig_of_run_;
  std::vector<double> timestamps_s_;
  VisualOdometry odometry_;
  std::optional<EkfSlam> ekf_;
  std::vector<int> ekf_keyframes_;
  std::optional<DepthBand> band_;
  size_t last_landmarks_ = 0;
};

}  // namespace hullmap::cli
