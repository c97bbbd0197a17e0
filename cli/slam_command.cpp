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
#include "odometry/lost_frames.h"
#include "slam_tracking.h"

namespace hullmap::cli {
namespace {

struct SlamOptions {
  std::string dive, output;
  SlamTrackingOptions tracking;
};

// The landmarks in the world frame: the sparse map, each with the frame
// it was found in.
std::string sparseMapPly(const std::vector<EkfSlam::MapPoint>& points) {
  std::string ply = plyHeaderStart({"hullmap slam: landmarks, world frame, metres; keyframe: the frame each was found in"});
  ply += "element vertex " + std::to_string(points.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\nproperty int keyframe\nend_header\n";
  for (const EkfSlam::MapPoint& point : points) {
    const Eigen::Vector3f world = point.world.cast<float>();
    appendPlyBytes(ply, world.data(), 3 * sizeof(float));
    appendPlyBytes(ply, &point.frame, sizeof(int));
  }
  return ply;
}

void runSlam(const SlamOptions& options) {
  const LoadedDive loaded = loadDive(options.dive);
  printWarnings(loaded.warnings);
  SlamTracking tracking(loaded, options.tracking);
  StagingFolder staging(options.output);
  const size_t frames = loaded.dive.frames.size();

  auto readPair = [&loaded](size_t k) {
    return std::pair{loaded.readColourImage(k, true), loaded.readColourImage(k, false)};
  };
  std::future<std::pair<cv::Mat3b, cv::Mat3b>> next = std::async(std::launch::async, readPair, 0);
  std::vector<double> adjustment_rms_px;
  int adjusted_landmarks = 0;
  long ekf_state_landmarks = 0;
  int placed_by_odometry = 0;
  double adjustment_s = 0;
  std::vector<TrackedFrame> tracked_frames;
  std::vector<int> corners;
  double tracking_s = 0;
  Progress progress("slam", static_cast<long>(frames));
  const auto start = std::chrono::steady_clock::now();
  for (size_t k = 0; k < frames; ++k) {
    const auto [left, right] = next.get();
    if (k + 1 < frames) next = std::async(std::launch::async, readPair, k + 1);
    SlamTracking::Step step = tracking.track(k, left, right);
    tracking_s += step.features_s + step.odometry_s;
    const TrackedFrame& tracked = step.tracked;
    if (tracked.adjustment && tracked.adjustment->observations > 0) {
      adjustment_rms_px.push_back(tracked.adjustment->rms_after_px);
      adjusted_landmarks += tracked.adjustment->landmarks;
      adjustment_s += tracked.adjustment->seconds;
    }
    ekf_state_landmarks += step.ekf_state_landmarks;
    placed_by_odometry += step.placed_by_odometry ? 1 : 0;
    corners.push_back(step.corners);
    tracked_frames.push_back(std::move(step.tracked));
    progress.advance();
  }
  progress.finish();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<double> timestamps;
  std::vector<int> segment_of;
  std::vector<TrackingStatus> statuses;
  for (size_t k = 0; k < frames; ++k) {
    timestamps.push_back(loaded.dive.frames[k].timestamp_s);
    segment_of.push_back(tracked_frames[k].segment);
    statuses.push_back(tracked_frames[k].status);
  }
  const SlamTracking::WholeDive whole_dive = tracking.closeLoopsAndAdjust(loaded, segment_of);
  const LoopClosureSummary& loops = whole_dive.loops;
  // Every frame moves with the keyframe it was tracked from, as the bundle
  // adjustment and the loop closure left it; lost frames that tracking
  // found its way back from are interpolated.
  std::vector<RigidTransform> frame_poses = tracking.framePoses();
  interpolateLostFrames(timestamps, segment_of, statuses, frame_poses);

  std::string table = "frame,timestamp_s,status,segment,keyframe,corners,landmarks,matches,inliers,rms_px\n";
  std::map<std::string, int> counts;
  std::vector<int> inliers;
  std::vector<StampedPose> poses, keyframe_poses;
  for (size_t k = 0; k < frames; ++k) {
    const TrackedFrame& tracked = tracked_frames[k];
    const std::string status = trackingStatusName(statuses[k]);
    ++counts[status];
    if (k > 0 && tracked.status != TrackingStatus::kLost) inliers.push_back(tracked.inliers);
    char line[256];
    std::snprintf(line, sizeof line, "%zu,%.9g,%s,%d,%d,%d,%d,%d,%d,%.3f\n", k, timestamps[k], status.c_str(),
                  tracked.segment, tracked.keyframe ? 1 : 0, corners[k], tracked.landmarks, tracked.matches,
                  tracked.inliers, tracked.rms_px);
    table += line;
    poses.push_back({timestamps[k], frame_poses[k]});
  }
  const std::vector<std::pair<int, RigidTransform>> keyframes = tracking.keyframes();
  for (const auto& [frame, pose] : keyframes) keyframe_poses.push_back({timestamps[static_cast<size_t>(frame)], pose});
  std::sort(inliers.begin(), inliers.end());
  std::sort(adjustment_rms_px.begin(), adjustment_rms_px.end());
  nlohmann::json summary = {
      {"dive", options.dive},
      {"frames", frames},
      {"frames_tracked", counts["tracked"]},
      {"frames_relocalised", counts["relocalised"]},
      {"frames_interpolated", counts["interpolated"]},
      {"frames_lost", counts["lost"]},
      {"segments", tracked_frames.empty() ? 0 : tracked_frames.back().segment + 1},
      {"keyframes", keyframes.size()},
      {"inliers_median", inliers.empty() ? 0 : inliers[inliers.size() / 2]},
      {"tracking_frames_per_second", tracking_s > 0 ? frames / tracking_s : 0.0},
      {"frames_per_second_with_decoding", wall_s > 0 ? frames / wall_s : 0.0},
      {"backend", slamBackendName(options.tracking.backend)},
      {"local_bundle_adjustment",
       {{"window_keyframes", options.tracking.odometry.window.keyframes >= 2 ? options.tracking.odometry.window.keyframes : 0},
        {"runs", adjustment_rms_px.size()},
        {"landmarks_mean", adjustment_rms_px.empty() ? 0.0 : double(adjusted_landmarks) / adjustment_rms_px.size()},
        {"rms_px_median", adjustment_rms_px.empty() ? 0.0 : adjustment_rms_px[adjustment_rms_px.size() / 2]},
        {"seconds", adjustment_s}}},
      {"loop_closure",
       {{"enabled", options.tracking.close_loops && options.tracking.backend == SlamBackend::kBundleAdjustment},
        {"candidates", loops.detection.candidates},
        {"verified", loops.detection.verified},
        {"closures", loops.closures},
        {"closures_rejected", loops.pose_graph.rejected},
        {"largest_correction_m", loops.largest_correction_m},
        {"pose_graph_edges", loops.pose_graph.edges},
        {"seconds", loops.detection.seconds + loops.pose_graph.seconds}}},
      {"model", slamModelName(options.tracking.model)}};
  if (whole_dive.global_adjustment) {
    const GlobalBundleAdjustmentSummary& adjusted = *whole_dive.global_adjustment;
    summary["global_bundle_adjustment"] = {{"keyframes", adjusted.keyframes},
                                           {"gauges", adjusted.gauges},
                                           {"landmarks", adjusted.landmarks},
                                           {"observations", adjusted.observations},
                                           {"observations_dropped", adjusted.observations_dropped},
                                           {"rms_before_px", adjusted.rms_before_px},
                                           {"rms_after_px", adjusted.rms_after_px},
                                           {"converged", adjusted.converged},
                                           {"seconds", adjusted.seconds}};
  }
  if (options.tracking.model == SlamModel::kPerspective) summary["perspective_fit_distance_m"] = tracking.perspectiveFitM();
  if (options.tracking.backend == SlamBackend::kEkf) {
    summary["ekf"] = {{"max_landmarks", options.tracking.ekf.max_landmarks},
                      {"state_landmarks_mean", frames > 0 ? double(ekf_state_landmarks) / frames : 0.0},
                      {"frames_placed_by_odometry", placed_by_odometry}};
  }
  const std::filesystem::path& folder = staging.path();
  writeFileAtomically((folder / "poses.tum").string(), trajectoryToTum(poses));
  writeFileAtomically((folder / "keyframes.tum").string(), trajectoryToTum(keyframe_poses));
  writeFileAtomically((folder / "frames.csv").string(), table);
  writeFileAtomically((folder / "map.ply").string(), sparseMapPly(tracking.map()));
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
      "the right image's green channel along their refractive epipolar curves and triangulated through the exact "
      "model; each frame's motion against the latest keyframe by RANSAC on the landmarks' points, refined on the "
      "exact refractive reprojection error; the latest keyframes and their shared landmarks adjusted together by a "
      "local bundle adjustment (Ceres) on that error, keyframes that see the same plates again tied by a pose graph "
      "and then every keyframe and landmark adjusted together (--backend ba, the default), or one EKF over the pose, "
      "its velocity and the landmarks in view with the refractive observation model (--backend ekf). Writes into --out (a new folder, whole or not at all): poses.tum (the "
      "left camera's world_from_camera, every frame; the world is the first frame's camera), keyframes.tum, "
      "frames.csv (each frame's status: tracked, relocalised, interpolated or lost, its segment and inliers), map.ply (the "
      "landmarks) and summary.json.\n\n"
      "Example:\n  hullmap slam demo-dive --out demo-dive/slam\n"
      "  hullmap slam demo-dive --out demo-dive/slam-perspective --model perspective\n"
      "  hullmap slam demo-dive --out demo-dive/slam-ekf --backend ekf\n"
      "  hullmap slam demo-dive --out demo-dive/slam-odometry --loop-closure false\n"
      "  hullmap eval poses --gt demo-dive/ground_truth/poses.tum --est demo-dive/slam/poses.tum");
  slam->add_option("dive", o->dive, "dive folder")->required();
  slam->add_option("--out", o->output, "folder to write (must not exist)")->required();
  addSlamTrackingOptions(*slam, o->tracking);
  slam->callback([o] { runSlam(*o); });
}

}  // namespace hullmap::cli
