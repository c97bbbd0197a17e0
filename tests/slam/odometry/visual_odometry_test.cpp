// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/visual_odometry.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "support/plate_stereo.h"

namespace hullmap {
namespace {

using testing_support::PlateStereo;

TEST(VisualOdometry, TracksAlongAPlateAndFlagsABlackFrameAsLostNotMeasured) {
  const PlateStereo scene;
  const StereoRig& rig = scene.rig;
  auto poseOf = [](int frame) {
    RigidTransform pose;
    pose.translation = Eigen::Vector3d(0.03 * frame, 0.002 * frame, 0);
    pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.004 * frame, Eigen::Vector3d::UnitZ()));
    return pose;
  };
  VisualOdometry odometry({});
  const ImageSize& size = rig.left.imageSize();
  for (int frame = 0; frame < 6; ++frame) {
    const RigidTransform truth = poseOf(frame);
    StereoFeatures features;
    if (frame == 3) {  // the lights failed
      const cv::Mat3b black(size.height, size.width, cv::Vec3b(0, 0, 0));
      features = detectStereoFeatures(black, black, scene.search);
    } else {
      features = scene.featuresAt(truth);
    }
    const TrackedFrame tracked = odometry.track(std::move(features), rig);
    if (frame == 3) {
      EXPECT_EQ(tracked.status, TrackingStatus::kLost);
      continue;
    }
    EXPECT_EQ(tracked.status, frame == 4 ? TrackingStatus::kRelocalised : TrackingStatus::kTracked) << frame;
    EXPECT_EQ(tracked.segment, 0);
    EXPECT_LT((tracked.world_from_camera.translation - truth.translation).norm(), 1e-3) << frame;
    EXPECT_LT(tracked.world_from_camera.rotation.angularDistance(truth.rotation) * 180 / M_PI, 0.05) << frame;
  }
  EXPECT_GE(odometry.keyframes().size(), 1u);
  EXPECT_EQ(odometry.keyframes().front().frame, 0);
  // The poses once the keyframes are adjusted: every frame's, still on the truth.
  const std::vector<RigidTransform> poses = odometry.framePoses();
  ASSERT_EQ(poses.size(), 6u);
  for (int frame : {0, 1, 2, 4, 5}) {
    EXPECT_LT((poses[frame].translation - poseOf(frame).translation).norm(), 1e-3) << frame;
  }
}

// A frame dropped (the rig moves twice as far to the next) and one
// repeated (it does not move at all): both are tracked, not lost.
TEST(VisualOdometry, TracksOverADroppedAndARepeatedFrame) {
  const PlateStereo scene;
  auto poseAt = [](double step) {
    RigidTransform pose;
    pose.translation = Eigen::Vector3d(0.03 * step, 0.002 * step, 0.001 * step);
    return pose;
  };
  VisualOdometry odometry({});
  const std::vector<double> steps = {0, 1, 3, 3, 4};  // step 2 dropped, step 3 twice
  for (double step : steps) {
    const TrackedFrame tracked = odometry.track(scene.featuresAt(poseAt(step)), scene.rig);
    EXPECT_EQ(tracked.status, TrackingStatus::kTracked) << step;
  }
  const std::vector<RigidTransform> poses = odometry.framePoses();
  for (size_t k = 0; k < steps.size(); ++k) {
    EXPECT_LT((poses[k].translation - poseAt(steps[k]).translation).norm(), 1e-3) << k;
  }
}

// A stretch of bare, even paint (nothing to find) while the rig moves a
// metre on: every frame of it is flagged lost, and tracking starts a new
// segment on the first frame with landmarks again, not on bare paint,
// and tracks the frames after it within that segment.
TEST(VisualOdometry, FlagsAStretchWithoutTextureAndStartsANewSegment) {
  const PlateStereo scene;
  const ImageSize& size = scene.rig.left.imageSize();
  const cv::Mat3b bare(size.height, size.width, cv::Vec3b(128, 128, 128));
  const std::vector<double> along = {0, 0.03, -1, -1, -1, -1, 1.0, 1.03, 1.06};  // -1: bare paint
  VisualOdometry odometry({});
  std::vector<TrackedFrame> tracked;
  for (double x : along) {
    RigidTransform pose;
    pose.translation = Eigen::Vector3d(x, 0, 0);
    StereoFeatures features = x < 0 ? detectStereoFeatures(bare, bare, scene.search) : scene.featuresAt(pose);
    tracked.push_back(odometry.track(std::move(features), scene.rig));
  }
  for (int frame : {2, 3, 4, 5}) {
    EXPECT_EQ(tracked[frame].status, TrackingStatus::kLost) << frame;
    EXPECT_FALSE(tracked[frame].keyframe) << frame;
    EXPECT_EQ(tracked[frame].segment, 0) << frame;
  }
  EXPECT_EQ(tracked[6].status, TrackingStatus::kLost);  // matches nothing before the stretch
  EXPECT_TRUE(tracked[6].keyframe);
  EXPECT_EQ(tracked[6].segment, 1);
  for (int frame : {7, 8}) {
    EXPECT_EQ(tracked[frame].status, TrackingStatus::kTracked) << frame;
    EXPECT_EQ(tracked[frame].segment, 1) << frame;
  }
  // Within the new segment the motion is measured again.
  const std::vector<RigidTransform> poses = odometry.framePoses();
  for (int frame : {7, 8}) {
    const Eigen::Vector3d moved = poses[frame].translation - poses[6].translation;
    EXPECT_LT((moved - Eigen::Vector3d(along[frame] - along[6], 0, 0)).norm(), 1e-3) << frame;
  }
}

}  // namespace
}  // namespace hullmap
