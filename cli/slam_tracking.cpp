// SPDX-License-Identifier: GPL-3.0-or-later
#include "slam_tracking.h"

#include <chrono>
#include <map>

#include "core/error.h"
#include "number_checks.h"
#include "stereo/perspective_rig.h"

namespace hullmap::cli {

std::string slamModelName(SlamModel model) {
  return model == SlamModel::kPerspective ? "perspective" : "refractive";
}

std::string slamBackendName(SlamBackend backend) { return backend == SlamBackend::kEkf ? "ekf" : "ba"; }

namespace {

// An option that takes one of an enum's names (in any case), and nothing else.
template <typename Choice>
void addChoiceOption(CLI::App& command, const std::string& flag, Choice& value, const std::vector<Choice>& choices,
                     std::string (*nameOf)(Choice), const std::string& description) {
  std::map<std::string, Choice> by_name;
  std::vector<std::string> names;
  std::string shown;  // as the help shows them: ba|ekf
  for (const Choice choice : choices) {
    by_name[nameOf(choice)] = choice;
    names.push_back(nameOf(choice));
    shown += (shown.empty() ? "" : "|") + nameOf(choice);
  }
  command
      .add_option_function<std::string>(
          flag, [&value, by_name](const std::string& name) { value = by_name.at(name); }, description)
      ->transform(CLI::IsMember(names, CLI::ignore_case).description(""))
      ->type_name(shown)
      ->default_str(nameOf(value));
}

}  // namespace

void addSlamTrackingOptions(CLI::App& command, SlamTrackingOptions& options) {
  command.add_option("--min-depth-m", options.min_depth_m, "nearest surface searched for")
      ->capture_default_str()
      ->check(finiteIn(0.01, 100, "m"));
  command.add_option("--max-depth-m", options.max_depth_m, "farthest surface searched for")
      ->capture_default_str()
      ->check(finiteIn(0.01, 100, "m"));
  addChoiceOption(command, "--model", options.model, {SlamModel::kRefractive, SlamModel::kPerspective}, slamModelName,
                  "camera model of the whole front end (stereo search, triangulation, motion): refractive (the "
                  "exact flat-port model) or perspective (a pinhole with distortion fitted in water, the "
                  "approximation to compare with)");
  addChoiceOption(command, "--backend", options.backend, {SlamBackend::kBundleAdjustment, SlamBackend::kEkf},
                  slamBackendName,
                  "what turns the landmarks into poses: ba (keyframe visual odometry and a local bundle adjustment "
                  "over a sliding window of keyframes) or ekf (the thesis' EKF-SLAM: one Kalman filter over the "
                  "pose, its velocity and the landmarks in view, with the refractive observation model)");
  command
      .add_option("--ekf-landmarks", options.ekf.max_landmarks,
                  "with --backend ekf: landmarks in the filter's state at once (its update costs their cube)")
      ->capture_default_str()
      ->check(CLI::Range(20, 400));
  command
      .add_option("--window-keyframes", options.odometry.window.keyframes,
                  "keyframes in the local bundle adjustment's sliding window (below 2: no bundle adjustment)")
      ->capture_default_str()
      ->check(CLI::Range(0, 20));
  command
      .add_option("--loop-closure", options.close_loops,
                  "with --backend ba: after tracking, find keyframes that see the same plates again (a survey's "
                  "next transect), spread the drift they reveal over the path by a pose graph, then adjust the "
                  "whole dive (see --global-adjustment); true or false")
      ->default_str("true")
      ->each([&options](const std::string&) { options.close_loops_asked = true; });
  command
      .add_option("--global-adjustment", options.adjust_whole_dive,
                  "with --loop-closure true and --window-keyframes 2 or more: after the pose graph, adjust every "
                  "keyframe and every landmark seen in more than one keyframe together on the camera model's "
                  "reprojection error (true or false)")
      ->default_str("true");
  command
      .add_option("--perspective-fit-m", options.perspective_fit_m,
                  "with --model perspective: the distance the pinhole is fitted at (default: the harmonic mean "
                  "of --min-depth-m and --max-depth-m)")
      ->check(finiteIn(0.01, 100, "m"));
}

// The camera model (the exact rig, or its perspective approximation) and
// its stereo search (pseudo-rectification, epipolar curves, remap tables)
// for the run of frames whose water the frame shares. Runs follow one
// another in time (LoadedDive::frameRigs), so only the present one is
// kept. Built in place: the search refers to the curves, the curves to
// the rectification.
struct SlamTracking::RunSearch {
  RunSearch(std::shared_ptr<const StereoRig> model_rig, const PseudoRectificationOptions& range)
      : rig(*model_rig), model(std::move(model_rig)), rectification(rig, range), curves(rectification), search(curves) {}
  const StereoRig& rig;
  std::shared_ptr<const StereoRig> model;
  PseudoRectification rectification;
  EpipolarCurves curves;
  StereoSearch search;
};

SlamTracking::SlamTracking(const LoadedDive& loaded, const SlamTrackingOptions& options)
    : options_(options), rigs_(loaded.frameRigs()), odometry_(options.odometry) {
  if (!(options.min_depth_m > 0 && options.max_depth_m > options.min_depth_m)) {
    throw InputError("slam: --min-depth-m must be above 0 and below --max-depth-m");
  }
  if (options.backend == SlamBackend::kEkf) {
    if (options.close_loops && options.close_loops_asked) {
      throw InputError("slam: --loop-closure works on the keyframes of --backend ba, not ekf");
    }
    ekf_.emplace(options.ekf);
  }
  for (const StereoFrame& frame : loaded.dive.frames) timestamps_s_.push_back(frame.timestamp_s);
  fit_m_ = options.perspective_fit_m > 0 ? options.perspective_fit_m
                                         : 2 / (1 / options.min_depth_m + 1 / options.max_depth_m);
}

SlamTracking::~SlamTracking() = default;

const SlamTracking::RunSearch& SlamTracking::searchOf(size_t frame) {
  const size_t run = rigs_.run_of[frame];
  if (!present_ || present_run_ != run) {
    present_.reset();
    PseudoRectificationOptions range;
    range.nearest_m = options_.min_depth_m;
    range.farthest_m = options_.max_depth_m;
    const StereoRig& exact = *rigs_.rig_of[frame];
    std::shared_ptr<const StereoRig>& model = model_rig_of_run_[run];
    if (!model) {
      model = options_.model == SlamModel::kPerspective ? std::make_shared<const StereoRig>(perspectiveRig(exact, fit_m_))
                                                        : rigs_.rig_of[frame];
    }
    present_ = std::make_unique<RunSearch>(model, range);
    present_run_ = run;
  }
  return *present_;
}

SlamTracking::Step SlamTracking::track(size_t frame, const cv::Mat3b& left, const cv::Mat3b& right) {
  using Clock = std::chrono::steady_clock;
  Step step;
  const auto start = Clock::now();
  // Searched first where the last frame's landmarks lie; over the whole
  // working range where that finds under half as many (the hull fell
  // away, or the view left it).
  const RunSearch& run = searchOf(frame);
  StereoFeatures features = detectStereoFeatures(left, right, run.search, options_.features, band_);
  if (band_ && features.size() < 0.5 * last_landmarks_) {
    features = detectStereoFeatures(left, right, run.search, options_.features);
  }
  band_ = landmarkDepthBand(features);
  last_landmarks_ = features.size();
  step.corners = features.corners;
  const auto detected = Clock::now();
  if (ekf_) {
    const EkfSlamFrame tracked = ekf_->track(std::move(features), run.rig, timestamps_s_.at(frame));
    step.tracked = tracked.tracked;
    step.ekf_state_landmarks = tracked.state_landmarks;
    step.placed_by_odometry = tracked.placed_by_odometry;
    if (tracked.tracked.keyframe) ekf_keyframes_.push_back(static_cast<int>(frame));
  } else {
    step.tracked = odometry_.track(std::move(features), run.rig);
  }
  step.features_s = std::chrono::duration<double>(detected - start).count();
  step.odometry_s = std::chrono::duration<double>(Clock::now() - detected).count();
  return step;
}

std::vector<RigidTransform> SlamTracking::framePoses() const {
  return ekf_ ? ekf_->framePoses() : odometry_.framePoses();
}

std::vector<std::pair<int, RigidTransform>> SlamTracking::keyframes() const {
  std::vector<std::pair<int, RigidTransform>> result;
  if (ekf_) {
    for (const int frame : ekf_keyframes_) result.emplace_back(frame, ekf_->framePoses().at(static_cast<size_t>(frame)));
  } else {
    for (const VisualOdometry::Keyframe& keyframe : odometry_.keyframes()) {
      result.emplace_back(keyframe.frame, keyframe.world_from_camera);
    }
  }
  return result;
}

std::vector<EkfSlam::MapPoint> SlamTracking::map() const {
  if (ekf_) return ekf_->map();
  std::vector<EkfSlam::MapPoint> points;
  for (const VisualOdometry::Keyframe& keyframe : odometry_.keyframes()) {
    for (const Eigen::Vector3d& point : keyframe.features.points) {
      points.push_back({keyframe.world_from_camera * point, keyframe.frame});
    }
  }
  return points;
}

SlamTracking::WholeDive SlamTracking::closeLoopsAndAdjust(const LoadedDive& loaded,
                                                          const std::vector<int>& segment_of_frame) {
  WholeDive result;
  if (!options_.close_loops || ekf_) return result;
  const std::vector<VisualOdometry::Keyframe>& tracked = odometry_.keyframes();
  std::vector<LoopClosureKeyframe> keyframes;
  for (const VisualOdometry::Keyframe& keyframe : tracked) {
    const size_t frame = static_cast<size_t>(keyframe.frame);
    const StereoRig* rig = model_rig_of_run_.at(rigs_.run_of[frame]).get();
    keyframes.push_back({{keyframe.world_from_camera, &keyframe.features, rig}, segment_of_frame.at(frame)});
  }
  // The images the features' windows were compared in, as detectStereoFeatures makes them.
  const KeyframeImages images = [&](int keyframe) {
    const size_t frame = static_cast<size_t>(tracked[static_cast<size_t>(keyframe)].frame);
    return std::array<cv::Mat1f, 2>{matchingChannel(loaded.readColourImage(frame, true)),
                                    matchingChannel(loaded.readColourImage(frame, false))};
  };
  ClosedLoops closed = hullmap::closeLoops(keyframes, images, options_.loops);
  result.loops = closed.summary;
  odometry_.moveKeyframes(closed.world_from_camera);
  if (!options_.adjust_whole_dive || options_.odometry.window.keyframes < 2) return result;
  std::vector<GlobalKeyframe> whole;
  for (size_t k = 0; k < tracked.size(); ++k) {
    whole.push_back({closed.world_from_camera[k], keyframes[k].keyframe.features, keyframes[k].keyframe.rig});
  }
  std::vector<LandmarkTrack> tracks = odometry_.landmarkTracks();
  tracks.insert(tracks.end(), closed.revisits.begin(), closed.revisits.end());
  GlobalBundleAdjustmentSummary adjusted;
  odometry_.moveKeyframes(adjustWholeDive(whole, tracks, options_.global_adjustment, &adjusted));
  result.global_adjustment = adjusted;
  return result;
}

}  // namespace hullmap::cli
