// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "dataset/trajectory.h"

namespace hullmap {

// How far an estimated trajectory lies from the true one, as the TUM RGB-D
// benchmark (Sturm et al. 2012) and the KITTI odometry benchmark (Geiger et
// al. 2012) define it:
// - the absolute trajectory error (ATE): the estimate aligned to the truth
//   by the rigid motion that best fits their positions (Umeyama 1991,
//   without scale: a stereo rig measures metres), then the distances
//   between the positions of the same times;
// - the relative pose error (RPE) over a length of path: for every pose,
//   the motion to the first pose at least that far along the true path,
//   estimated against true, its translation error as a percentage of the
//   length and its rotation error in degrees per metre (KITTI's figures,
//   so that a drift of 1 % reads as 1).
struct TrajectoryEvaluationOptions {
  // Poses are paired by time: an estimate within this of a true pose (the
  // TUM tools' default).
  double max_time_difference_s = 0.02;
  std::vector<double> rpe_lengths_m = {1, 2, 5};
  // Align with a scale as well, for a monocular estimate (structure from
  // motion on one camera), whose unit is unknown: the estimate is scaled
  // first, by the similarity that fits the positions best, and then
  // measured as a metric one.
  bool with_scale = false;
};

struct RelativePoseError {
  double length_m = 0;
  int segments = 0;  // poses with a partner that far along; 0: the path is shorter
  double translation_percent = 0;   // mean over the segments
  double rotation_deg_per_m = 0;    // mean over the segments
};

struct TrajectoryEvaluation {
  int truth_poses = 0, estimate_poses = 0;
  // The pairs, in the truth's order: the true position, the aligned
  // estimate's, the distance along the true path and the error.
  std::vector<double> timestamps_s;
  std::vector<Eigen::Vector3d> truth_positions, aligned_positions;
  std::vector<double> path_m, error_m;
  RigidTransform truth_from_estimate;  // the alignment, of the scaled estimate
  double scale = 1;                    // the estimate's translations multiplied by this first
  double path_length_m = 0;
  double ate_rmse_m = 0, ate_mean_m = 0, ate_median_m = 0, ate_max_m = 0;
  double ate_percent_of_path = 0;
  std::vector<RelativePoseError> rpe;  // one per options.rpe_lengths_m
};

// Throws InputError where fewer than three poses pair up, or the paired
// true positions do not span a path (all at one place).
TrajectoryEvaluation evaluateTrajectory(const std::vector<StampedPose>& truth, const std::vector<StampedPose>& estimate,
                                        const TrajectoryEvaluationOptions& options = {});

}  // namespace hullmap
