// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/trajectory_evaluation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/error.h"

namespace hullmap {
namespace {

// A straight path along x, a pose every 0.125 m (a step exact in binary,
// so that the lengths of path add up exactly), 10 per second.
std::vector<StampedPose> straightPath(int poses) {
  std::vector<StampedPose> path;
  for (int i = 0; i < poses; ++i) {
    StampedPose pose;
    pose.timestamp_s = 0.1 * i;
    pose.world_from_camera.translation = Eigen::Vector3d(0.125 * i, 0, 0);
    path.push_back(pose);
  }
  return path;
}

RigidTransform someMotion() {
  RigidTransform motion;
  motion.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  motion.translation = Eigen::Vector3d(4, -2, 9);
  return motion;
}

// The straight path made wavy, so that an alignment has a plane to fix,
// and the same path seen from another world frame (someMotion).
struct WavyPath {
  std::vector<StampedPose> truth, moved;
};
WavyPath wavyPath() {
  WavyPath path{straightPath(81), {}};
  path.moved = path.truth;
  for (size_t i = 0; i < path.truth.size(); ++i) {
    path.truth[i].world_from_camera.translation.y() = 0.3 * std::sin(0.5 * static_cast<double>(i));
    path.moved[i].world_from_camera = someMotion() * path.truth[i].world_from_camera;
  }
  return path;
}

TEST(TrajectoryEvaluation, AnEstimateInAnotherWorldFrameHasNoError) {
  const auto [truth, estimate] = wavyPath();
  const TrajectoryEvaluation evaluation = evaluateTrajectory(truth, estimate);
  EXPECT_EQ(evaluation.error_m.size(), truth.size());
  EXPECT_LT(evaluation.ate_rmse_m, 1e-9);
  ASSERT_EQ(evaluation.rpe.size(), 3u);
  for (const RelativePoseError& rpe : evaluation.rpe) {
    EXPECT_GT(rpe.segments, 0);
    EXPECT_LT(rpe.translation_percent, 1e-7);
    EXPECT_LT(rpe.rotation_deg_per_m, 1e-6);
  }
  const RigidTransform recovered = evaluation.truth_from_estimate * someMotion();
  EXPECT_LT(recovered.translation.norm(), 1e-9);
  EXPECT_LT(recovered.rotation.angularDistance(Eigen::Quaterniond::Identity()), 1e-9);
}

// A monocular estimate: in another frame and a third of the size. Without
// the scale that is an error; with it, none.
TEST(TrajectoryEvaluation, AlignsAMonocularEstimateWithItsScale) {
  auto [truth, estimate] = wavyPath();
  for (StampedPose& pose : estimate) pose.world_from_camera.translation /= 3;
  EXPECT_GT(evaluateTrajectory(truth, estimate).ate_rmse_m, 0.1);
  TrajectoryEvaluationOptions options;
  options.with_scale = true;
  const TrajectoryEvaluation evaluation = evaluateTrajectory(truth, estimate, options);
  EXPECT_NEAR(evaluation.scale, 3.0, 1e-9);
  EXPECT_LT(evaluation.ate_rmse_m, 1e-9);
  for (const RelativePoseError& rpe : evaluation.rpe) EXPECT_LT(rpe.translation_percent, 1e-7);
}

TEST(TrajectoryEvaluation, AScaleDriftOfOnePercentReadsAsOnePercent) {
  // 10 m along x, the estimate 1 % too long.
  const std::vector<StampedPose> truth = straightPath(81);
  std::vector<StampedPose> estimate = truth;
  for (StampedPose& pose : estimate) pose.world_from_camera.translation *= 1.01;
  const TrajectoryEvaluation evaluation = evaluateTrajectory(truth, estimate);
  EXPECT_DOUBLE_EQ(evaluation.path_length_m, 10.0);
  // The best rigid fit centres the stretch: the errors are 1 % of the
  // distances from the path's middle, whose rms over a uniform run of
  // poses is sqrt((n^2 - 1) / 12) steps.
  const double expected_rmse = 0.01 * 0.125 * std::sqrt((81.0 * 81.0 - 1) / 12);
  EXPECT_NEAR(evaluation.ate_rmse_m, expected_rmse, 1e-9);
  EXPECT_NEAR(evaluation.ate_max_m, 0.05, 1e-9);
  EXPECT_NEAR(evaluation.ate_percent_of_path, 100 * expected_rmse / 10, 1e-9);
  for (const RelativePoseError& rpe : evaluation.rpe) {
    EXPECT_NEAR(rpe.translation_percent, 1.0, 1e-9) << rpe.length_m << " m";
    EXPECT_NEAR(rpe.rotation_deg_per_m, 0.0, 1e-9);
  }
  // Segments start at every pose with a partner that far along: 81 poses
  // 0.125 m apart, 8 steps to a metre.
  EXPECT_EQ(evaluation.rpe[0].segments, 81 - 8);
  EXPECT_EQ(evaluation.rpe[2].segments, 81 - 40);
}

TEST(TrajectoryEvaluation, ARotationDriftReadsInDegreesPerMetre) {
  const std::vector<StampedPose> truth = straightPath(81);
  std::vector<StampedPose> estimate = truth;
  // The camera turns 1 degree about its own z per metre, unlike the truth.
  for (StampedPose& pose : estimate) {
    const double degrees = pose.world_from_camera.translation.x();
    pose.world_from_camera.rotation = Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitX());
  }
  const TrajectoryEvaluation evaluation = evaluateTrajectory(truth, estimate);
  EXPECT_LT(evaluation.ate_rmse_m, 1e-9);  // the positions agree
  for (const RelativePoseError& rpe : evaluation.rpe) EXPECT_NEAR(rpe.rotation_deg_per_m, 1.0, 1e-9);
}

TEST(TrajectoryEvaluation, PairsPosesByTimeAndLeavesOutThoseWithoutAPartner) {
  const std::vector<StampedPose> truth = straightPath(41);
  std::vector<StampedPose> estimate;
  for (size_t i = 0; i < truth.size(); i += 2) {
    StampedPose pose = truth[i];
    pose.timestamp_s += 0.005;  // another clock's rounding
    estimate.push_back(pose);
  }
  std::reverse(estimate.begin(), estimate.end());  // the order of the file does not matter
  const TrajectoryEvaluation evaluation = evaluateTrajectory(truth, estimate);
  EXPECT_EQ(evaluation.error_m.size(), 21u);
  EXPECT_EQ(evaluation.truth_poses, 41);
  EXPECT_EQ(evaluation.estimate_poses, 21);
  EXPECT_LT(evaluation.ate_rmse_m, 1e-9);
  EXPECT_DOUBLE_EQ(evaluation.path_length_m, 5.0);

  // Half a frame late is no pair at the TUM tools' 20 ms.
  for (StampedPose& pose : estimate) pose.timestamp_s += 0.045;
  EXPECT_THROW(evaluateTrajectory(truth, estimate), InputError);
  TrajectoryEvaluationOptions lenient;
  lenient.max_time_difference_s = 0.06;
  EXPECT_EQ(evaluateTrajectory(truth, estimate, lenient).error_m.size(), 21u);
}

TEST(TrajectoryEvaluation, RefusesWhatCannotBeEvaluated) {
  const std::vector<StampedPose> truth = straightPath(10);
  EXPECT_THROW(evaluateTrajectory(truth, {}), InputError);
  EXPECT_THROW(evaluateTrajectory(truth, std::vector<StampedPose>(truth.begin(), truth.begin() + 2)), InputError);
  std::vector<StampedPose> standing = truth;
  for (StampedPose& pose : standing) pose.world_from_camera.translation.setZero();
  EXPECT_THROW(evaluateTrajectory(standing, standing), InputError);
  // An estimate that never moved (tracking lost every frame) is named as such.
  try {
    evaluateTrajectory(truth, standing);
    ADD_FAILURE() << "an estimate at one place was evaluated";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("estimated poses all lie at one place"), std::string::npos) << error.what();
  }
  TrajectoryEvaluationOptions bad;
  bad.rpe_lengths_m = {1, NAN};
  EXPECT_THROW(evaluateTrajectory(truth, truth, bad), InputError);
}

TEST(TrajectoryEvaluation, APathShorterThanALengthHasNoSegmentsOfIt) {
  const TrajectoryEvaluation evaluation = evaluateTrajectory(straightPath(17), straightPath(17));  // 2 m
  EXPECT_GT(evaluation.rpe[0].segments, 0);
  EXPECT_GT(evaluation.rpe[1].segments, 0);
  EXPECT_EQ(evaluation.rpe[2].segments, 0);
}

}  // namespace
}  // namespace hullmap
