// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/staging_folder.h"
#include "dataset/loaded_dive.h"
#include "dataset/ply_file.h"
#include "dataset/trajectory.h"
#include "number_checks.h"
#include "odometry/visual_odometry.h"
#include "stereo/perspective_rig.h"

namespace hullmap::cli {
namespace {

enum class SlamModel { kRefractive, kPerspective };

struct SlamOptions {
  std::string dive, output;
  double min_depth_m = 0.3, max_depth_m = 3.0;
  SlamModel model = SlamModel::kRefractive;
  // Where the perspective approximation is fitted; 0: the working range's
  // reference distance (its harmonic mean), as the stereo benchmark does.
  double perspective_fit_m = 0;
  StereoFeatureOptions features;
  VisualOdometryOptions odometry;
};

// The camera model (the exact rig, or its perspective approximation) and
// its stereo search (pseudo-rectification, epipolar curves, remap tables)
// for the run of frames whose water the frame shares. Runs follow one
// another in time (LoadedDive::frameRigs), so only the present one is kept.
class SearchOfRuns {
 public:
  SearchOfRuns(const LoadedDive& loaded, const SlamOptions& options)
      : rigs_(loaded.frameRigs()), model_(options.model) {
    range_.nearest_m = options.min_depth_m;
    range_.farthest_m = options.max_depth_m;
    fit_m_ = options.perspective_fit_m > 0 ? options.perspective_fit_m
                                           : 2 / (1 / options.min_depth_m + 1 / options.max_depth_m);
  }
  struct RunSearch {
    // Built in place: the search refers to the curves, the curves to the rectification.
    RunSearch(StereoRig model_rig, const PseudoRectificationOptions& range)
        : rig(std::move(model_rig)), rectification(rig, range), curves(rectification), search(curves) {}
    StereoRig rig;
    PseudoRectification rectification;
    EpipolarCurves curves;
    StereoSearch search;
  };
  const RunSearch& of(size_t frame) {
    const size_t run = rigs_.run_of[frame];
    if (!present_ || present_run_ != run) {
      present_.reset();
      const StereoRig& exact = *rigs_.rig_of[frame];
      present_ = std::make_unique<RunSearch>(model_ == SlamModel::kPerspective ? perspectiveRig(exact, fit_m_) : exact,
                                             range_);
      present_run_ = run;
    }
    return *present_;
  }
  double perspectiveFitM() const { return fit_m_; }

 private:
  LoadedDive::FrameRigs rigs_;
  SlamModel model_;
  PseudoRectificationOptions range_;
  double fit_m_ = 0;
  std::unique_ptr<RunSearch> present_;
  size_t present_run_ = 0;
};

// The keyframes' landmarks in the world frame: the sparse map.
std::string sparseMapPly(const std::vector<VisualOdometry::Keyframe>& keyframes) {
  size_t points = 0;
  for (const auto& keyframe : keyframes) points += keyframe.features.size();
  std::string ply = plyHeaderStart({"hullmap slam: keyframe landmarks, world frame, metres"});
  ply += "element vertex " + std::to_string(points) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty int keyframe\nend_header\n";
  for (const auto& keyframe : keyframes) {
    for (const Eigen::Vector3d& point : keyframe.features.points) {
      const Eigen::Vector3f world = (keyframe.world_from_camera * point).cast<float>();
      appendPlyBytes(ply, world.data(), 3 * sizeof(float));
      appendPlyBytes(ply, &keyframe.frame, sizeof(int));
    }
  }
  return ply;
}

void runSlam(const SlamOptions& options) {
  if (!(options.min_depth_m > 0 && options.max_depth_m > options.min_depth_m)) {
    throw InputError("slam: --min-depth-m must be above 0 and below --max-depth-m");
  }
  const LoadedDive loaded = loadDive(options.dive);
  printWarnings(loaded.warnings);
  StagingFolder staging(options.output);
  const size_t frames = loaded.dive.frames.size();
  SearchOfRuns searches(loaded, options);
  VisualOdometry odometry(options.odometry);

  auto readPair = [&loaded](size_t k) {
    return std::pair{loaded.readColourImage(k, true), loaded.readColourImage(k, false)};
  };
  std::future<std::pair<cv::Mat3b, cv::Mat3b>> next = std::async(std::launch::async, readPair, 0);
  std::vector<double> adjustment_rms_px;
  int adjusted_landmarks = 0;
  double adjustment_s = 0;
  std::string table = "frame,timestamp_s,status,segment,keyframe,corners,landmarks,matches,inliers,rms_px\n";
  std::map<std::string, int> counts;
  std::vector<int> inliers;
  double tracking_s = 0;
  std::optional<DepthBand> band;
  size_t last_landmarks = 0;
  int segments = 0;
  Progress progress("slam", static_cast<long>(frames));
  const auto start = std::chrono::steady_clock::now();
  for (size_t k = 0; k < frames; ++k) {
    const auto [left, right] = next.get();
    if (k + 1 < frames) next = std::async(std::launch::async, readPair, k + 1);
    const auto tracking_start = std::chrono::steady_clock::now();
    // Searched first where the last frame's landmarks lie; over the whole
    // working range where that finds under half as many (the hull fell
    // away, or the view left it).
    const SearchOfRuns::RunSearch& run = searches.of(k);
    StereoFeatures features = detectStereoFeatures(left, right, run.search, options.features, band);
    if (band && features.size() < 0.5 * last_landmarks) {
      features = detectStereoFeatures(left, right, run.search, options.features);
    }
    band = landmarkDepthBand(features);
    last_landmarks = features.size();
    const int corners = features.corners;
    const TrackedFrame tracked = odometry.track(std::move(features), run.rig);
    tracking_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - tracking_start).count();

    segments = std::max(segments, tracked.segment + 1);
    const double timestamp = loaded.dive.frames[k].timestamp_s;
    if (tracked.adjustment && tracked.adjustment->observations > 0) {
      adjustment_rms_px.push_back(tracked.adjustment->rms_after_px);
      adjusted_landmarks += tracked.adjustment->landmarks;
      adjustment_s += tracked.adjustment->seconds;
    }
    const std::string status = trackingStatusName(tracked.status);
    ++counts[status];
    if (k > 0 && tracked.status != TrackingStatus::kLost) inliers.push_back(tracked.inliers);
    char line[256];
    std::snprintf(line, sizeof line, "%zu,%.9g,%s,%d,%d,%d,%d,%d,%d,%.3f\n", k, timestamp, status.c_str(),
                  tracked.segment, tracked.keyframe ? 1 : 0, corners, tracked.landmarks, tracked.matches,
                  tracked.inliers, tracked.rms_px);
    table += line;
    progress.advance();
  }
  progress.finish();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Every frame moves with the keyframe it was tracked from, as the bundle
  // adjustment left it.
  const std::vector<RigidTransform> frame_poses = odometry.framePoses();
  std::vector<StampedPose> poses, keyframe_poses;
  for (size_t k = 0; k < frames; ++k) poses.push_back({loaded.dive.frames[k].timestamp_s, frame_poses[k]});
  for (const VisualOdometry::Keyframe& keyframe : odometry.keyframes()) {
    keyframe_poses.push_back({loaded.dive.frames[static_cast<size_t>(keyframe.frame)].timestamp_s, keyframe.world_from_camera});
  }
  std::sort(inliers.begin(), inliers.end());
  std::sort(adjustment_rms_px.begin(), adjustment_rms_px.end());
  nlohmann::json summary = {
      {"dive", options.dive},
      {"frames", frames},
      {"frames_tracked", counts["tracked"]},
      {"frames_relocalised", counts["relocalised"]},
      {"frames_lost", counts["lost"]},
      {"segments", segments},
      {"keyframes", odometry.keyframes().size()},
      {"inliers_median", inliers.empty() ? 0 : inliers[inliers.size() / 2]},
      {"tracking_frames_per_second", tracking_s > 0 ? frames / tracking_s : 0.0},
      {"frames_per_second_with_decoding", wall_s > 0 ? frames / wall_s : 0.0},
      {"backend", options.odometry.window.keyframes >= 2 ? "keyframe visual odometry and local bundle adjustment"
                                                         : "keyframe visual odometry"},
      {"local_bundle_adjustment",
       {{"window_keyframes", options.odometry.window.keyframes >= 2 ? options.odometry.window.keyframes : 0},
        {"runs", adjustment_rms_px.size()},
        {"landmarks_mean", adjustment_rms_px.empty() ? 0.0 : double(adjusted_landmarks) / adjustment_rms_px.size()},
        {"rms_px_median", adjustment_rms_px.empty() ? 0.0 : adjustment_rms_px[adjustment_rms_px.size() / 2]},
        {"seconds", adjustment_s}}},
      {"model", options.model == SlamModel::kPerspective ? "perspective" : "refractive"}};
  if (options.model == SlamModel::kPerspective) summary["perspective_fit_distance_m"] = searches.perspectiveFitM();
  const std::filesystem::path& folder = staging.path();
  writeFileAtomically((folder / "poses.tum").string(), trajectoryToTum(poses));
  writeFileAtomically((folder / "keyframes.tum").string(), trajectoryToTum(keyframe_poses));
  writeFileAtomically((folder / "frames.csv").string(), table);
  writeFileAtomically((folder / "map.ply").string(), sparseMapPly(odometry.keyframes()));
  writeFileAtomically((folder / "summary.json").string(), summary.dump(2) + "\n");
  staging.commit();
  std::printf("%s\n", summary.dump(2).c_str());
}

}  // namespace

void addSlamCommand(CLI::App& app) {
  auto o = std::make_shared<SlamOptions>();
  CLI::App* slam = app.add_subcommand(
      "slam",
      "the dive's own camera poses from its stereo images: ORB corners on the equalised luminance, found again in "
      "the right image along their refractive epipolar curves and triangulated through the exact model; each "
      "frame's motion against the latest keyframe by RANSAC on the landmarks' points, refined on the exact "
      "refractive reprojection error. Writes into --out (a new folder, whole or not at all): poses.tum (the "
      "left camera's world_from_camera, every frame; the world is the first frame's camera), keyframes.tum, "
      "frames.csv (each frame's status: tracked, relocalised or lost, its segment and inliers), map.ply (the "
      "keyframes' landmarks) and summary.json.\n\n"
      "Example:\n  hullmap slam demo-dive --out demo-dive/slam\n"
      "  hullmap eval poses --gt demo-dive/ground_truth/poses.tum --est demo-dive/slam/poses.tum");
  slam->add_option("dive", o->dive, "dive folder")->required();
  slam->add_option("--out", o->output, "folder to write (must not exist)")->required();
  slam->add_option("--min-depth-m", o->min_depth_m, "nearest surface searched for")
      ->capture_default_str()
      ->check(finiteIn(0.01, 100, "m"));
  slam->add_option("--max-depth-m", o->max_depth_m, "farthest surface searched for")
      ->capture_default_str()
      ->check(finiteIn(0.01, 100, "m"));
  const std::map<std::string, SlamModel> models{{"refractive", SlamModel::kRefractive},
                                                {"perspective", SlamModel::kPerspective}};
  slam->add_option("--model", o->model,
                   "camera model of the whole front end (stereo search, triangulation, motion): refractive (the "
                   "exact flat-port model) or perspective (a pinhole with distortion fitted in water, the "
                   "approximation to compare with)")
      ->transform(CLI::CheckedTransformer(models, CLI::ignore_case))
      ->default_str("refractive");
  slam->add_option("--window-keyframes", o->odometry.window.keyframes,
                   "keyframes in the local bundle adjustment's sliding window (below 2: no bundle adjustment)")
      ->capture_default_str()
      ->check(CLI::Range(0, 20));
  slam->add_option("--perspective-fit-m", o->perspective_fit_m,
                   "with --model perspective: the distance the pinhole is fitted at (default: the harmonic mean "
                   "of --min-depth-m and --max-depth-m)")
      ->check(finiteIn(0.01, 100, "m"));
  slam->callback([o] { runSlam(*o); });
}

}  // namespace hullmap::cli
