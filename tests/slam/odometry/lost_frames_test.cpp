// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/lost_frames.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace hullmap {
namespace {

RigidTransform at(double x, double yaw) {
  RigidTransform pose;
  pose.translation = Eigen::Vector3d(x, 0, 0);
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return pose;
}

constexpr auto kTracked = TrackingStatus::kTracked;
constexpr auto kLost = TrackingStatus::kLost;

TEST(LostFrames, InterpolatesARunBetweenMeasuredFramesInTime) {
  // Frames 2 and 3 lost, their guesses far off; frame 4 relocalised.
  const std::vector<double> times = {0, 1, 2, 4, 5};
  const std::vector<int> segments = {0, 0, 0, 0, 0};
  std::vector<TrackingStatus> statuses = {kTracked, kTracked, kLost, kLost, TrackingStatus::kRelocalised};
  std::vector<RigidTransform> poses = {at(0, 0), at(1, 0.1), at(9, 2), at(9, 2), at(5, 0.5)};
  interpolateLostFrames(times, segments, statuses, poses);
  EXPECT_EQ(statuses[2], TrackingStatus::kInterpolated);
  EXPECT_EQ(statuses[3], TrackingStatus::kInterpolated);
  EXPECT_EQ(statuses[4], TrackingStatus::kRelocalised);
  // Frame 2 a quarter of the way from frame 1 (t 1) to frame 4 (t 5), frame 3 three quarters.
  EXPECT_NEAR(poses[2].translation.x(), 2.0, 1e-12);
  EXPECT_NEAR(poses[3].translation.x(), 4.0, 1e-12);
  EXPECT_NEAR(poses[2].rotation.angularDistance(at(0, 0.2).rotation), 0, 1e-12);
  EXPECT_NEAR(poses[3].rotation.angularDistance(at(0, 0.4).rotation), 0, 1e-12);
}

TEST(LostFrames, KeepsWhatNothingMeasuredFollowsInItsSegment) {
  const std::vector<double> times = {0, 1, 2, 3, 4, 5};
  // Lost 1-2, then a new segment from frame 3; lost again at the end.
  const std::vector<int> segments = {0, 0, 0, 1, 1, 1};
  std::vector<TrackingStatus> statuses = {kTracked, kLost, kLost, kLost, kTracked, kLost};
  const std::vector<RigidTransform> guessed = {at(0, 0), at(1, 0), at(2, 0), at(3, 0), at(4, 0), at(5, 0)};
  std::vector<RigidTransform> poses = guessed;
  interpolateLostFrames(times, segments, statuses, poses);
  for (size_t k : {1u, 2u, 3u, 5u}) {
    EXPECT_EQ(statuses[k], kLost) << k;
    EXPECT_EQ(poses[k].translation, guessed[k].translation) << k;
  }
}

}  // namespace
}  // namespace hullmap
