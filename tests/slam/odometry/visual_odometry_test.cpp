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

}  // namespace
}  // namespace hullmap
