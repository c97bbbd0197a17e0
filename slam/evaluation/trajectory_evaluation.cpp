// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/trajectory_evaluation.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "geometry/rigid_alignment.h"

namespace hullmap {
namespace {

std::vector<StampedPose> sortedByTime(std::vector<StampedPose> poses) {
  std::stable_sort(poses.begin(), poses.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.timestamp_s < b.timestamp_s; });
  return poses;
}

// The index of the pose nearest in time to t (poses sorted, not empty).
size_t nearestInTime(const std::vector<StampedPose>& poses, double t) {
  const auto after = std::lower_bound(poses.begin(), poses.end(), t,
                                      [](const StampedPose& pose, double time) { return pose.timestamp_s < time; });
  if (after == poses.begin()) return 0;
  if (after == poses.end()) return poses.size() - 1;
  const auto before = after - 1;
  return static_cast<size_t>((t - before->timestamp_s <= after->timestamp_s - t ? before : after) - poses.begin());
}

double rotationAngle(const Eigen::Quaterniond& rotation) {
  const Eigen::Quaterniond q = rotation.normalized();
  return 2 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

}  // namespace

TrajectoryEvaluation evaluateTrajectory(const std::vector<StampedPose>& truth_poses,
                                        const std::vector<StampedPose>& estimate_poses,
                                        const TrajectoryEvaluationOptions& options) {
  if (!(options.max_time_difference_s >= 0) || !std::isfinite(options.max_time_difference_s)) {
    throw InputError("trajectory evaluation: the largest time difference must be finite and at least 0");
  }
  for (double length : options.rpe_lengths_m) {
    if (!(length > 0) || !std::isfinite(length)) {
      throw InputError("trajectory evaluation: each relative pose error's length of path must be finite and above 0");
    }
  }
  TrajectoryEvaluation result;
  result.truth_poses = static_cast<int>(truth_poses.size());
  result.estimate_poses = static_cast<int>(estimate_poses.size());
  if (truth_poses.empty() || estimate_poses.empty()) {
    throw InputError("trajectory evaluation: both trajectories need poses");
  }
  const std::vector<StampedPose> truth = sortedByTime(truth_poses);
  std::vector<StampedPose> estimate = sortedByTime(estimate_poses);

  // Pairs of mutually nearest poses in time, within the tolerance.
  std::vector<const StampedPose*> true_pairs, estimated_pairs;
  for (size_t t = 0; t < truth.size(); ++t) {
    const size_t e = nearestInTime(estimate, truth[t].timestamp_s);
    if (nearestInTime(truth, estimate[e].timestamp_s) != t) continue;
    if (!(std::abs(estimate[e].timestamp_s - truth[t].timestamp_s) <= options.max_time_difference_s)) continue;
    true_pairs.push_back(&truth[t]);
    estimated_pairs.push_back(&estimate[e]);
  }
  if (true_pairs.size() < 3) {
    throw InputError("trajectory evaluation: " + std::to_string(true_pairs.size()) +
                     " poses of the estimate lie within " + std::to_string(options.max_time_difference_s) +
                     " s of a true pose; at least 3 are needed (do the two files share a clock?)");
  }
  std::vector<Eigen::Vector3d> from, to;
  for (size_t i = 0; i < true_pairs.size(); ++i) {
    from.push_back(estimated_pairs[i]->world_from_camera.translation);
    to.push_back(true_pairs[i]->world_from_camera.translation);
  }
  double path = 0;
  for (size_t i = 0; i < to.size(); ++i) {
    if (i > 0) path += (to[i] - to[i - 1]).norm();
    result.path_m.push_back(path);
  }
  result.path_length_m = path;
  if (options.with_scale) {
    const std::optional<SimilarityAlignment> similarity = alignSimilarly(from, to);
    if (similarity) {
      result.scale = similarity->scale;
      for (StampedPose& pose : estimate) pose.world_from_camera.translation *= result.scale;
      for (Eigen::Vector3d& position : from) position *= result.scale;
    }
  }
  if (!(path > 0)) {
    throw InputError("trajectory evaluation: the paired true poses all lie at one place; there is no path to align");
  }
  const std::optional<RigidTransform> alignment = alignRigidly(from, to);
  if (!alignment) {
    throw InputError("trajectory evaluation: the paired estimated poses all lie at one place; there is nothing to "
                     "align (did tracking lose every frame?)");
  }
  result.truth_from_estimate = *alignment;

  double squares = 0, sum = 0;
  for (size_t i = 0; i < to.size(); ++i) {
    const Eigen::Vector3d aligned = *alignment * from[i];
    const double error = (aligned - to[i]).norm();
    result.timestamps_s.push_back(true_pairs[i]->timestamp_s);
    result.truth_positions.push_back(to[i]);
    result.aligned_positions.push_back(aligned);
    result.error_m.push_back(error);
    squares += error * error;
    sum += error;
    result.ate_max_m = std::max(result.ate_max_m, error);
  }
  const double n = static_cast<double>(to.size());
  result.ate_rmse_m = std::sqrt(squares / n);
  result.ate_mean_m = sum / n;
  std::vector<double> sorted = result.error_m;
  std::sort(sorted.begin(), sorted.end());
  result.ate_median_m = sorted.size() % 2 ? sorted[sorted.size() / 2]
                                          : 0.5 * (sorted[sorted.size() / 2 - 1] + sorted[sorted.size() / 2]);
  result.ate_percent_of_path = 100 * result.ate_rmse_m / path;

  for (double length : options.rpe_lengths_m) {
    RelativePoseError rpe;
    rpe.length_m = length;
    double translation = 0, rotation = 0;
    size_t j = 0;
    for (size_t i = 0; i < to.size(); ++i) {
      j = std::max(j, i);
      while (j < to.size() && result.path_m[j] - result.path_m[i] < length) ++j;
      if (j == to.size()) break;
      const RigidTransform true_motion = true_pairs[i]->world_from_camera.inverse() * true_pairs[j]->world_from_camera;
      const RigidTransform estimated_motion =
          estimated_pairs[i]->world_from_camera.inverse() * estimated_pairs[j]->world_from_camera;
      const RigidTransform error = true_motion.inverse() * estimated_motion;
      translation += error.translation.norm() / length;
      rotation += rotationAngle(error.rotation) * 180 / M_PI / length;
      ++rpe.segments;
    }
    if (rpe.segments > 0) {
      rpe.translation_percent = 100 * translation / rpe.segments;
      rpe.rotation_deg_per_m = rotation / rpe.segments;
    }
    result.rpe.push_back(rpe);
  }
  return result;
}

}  // namespace hullmap
