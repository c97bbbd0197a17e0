// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/ekf_slam.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "support/plate_stereo.h"

namespace hullmap {
namespace {

using testing_support::PlateStereo;

// The rig glides along the plate at 0.3 m/s while turning slowly, ten
// frames a second.
RigidTransform poseAt(double t) {
  RigidTransform pose;
  pose.translation = Eigen::Vector3d(0.3 * t, 0.02 * t, 0.01 * t);
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.04 * t, Eigen::Vector3d::UnitZ()));
  return pose;
}

// On the truth to a millimetre or two (the filter replaces landmarks as
// the view moves on, so it drifts as a keyframe odometry does), and
// within its own uncertainty: a filter that claims to know its pose
// better than it does gates away the very landmarks that would correct it.
TEST(EkfSlam, TracksAlongAPlateWithinItsOwnUncertainty) {
  const PlateStereo scene;
  EkfSlamOptions options;
  options.max_landmarks = 60;
  EkfSlam filter(options);
  for (int frame = 0; frame < 8; ++frame) {
    const double t = 0.1 * frame;
    const RigidTransform truth = poseAt(t);
    const EkfSlamFrame result = filter.track(scene.featuresAt(truth), scene.rig, t);
    const TrackedFrame& tracked = result.tracked;
    EXPECT_EQ(tracked.status, TrackingStatus::kTracked) << frame;
    EXPECT_LE(result.state_landmarks, options.max_landmarks) << frame;
    EXPECT_GT(result.state_landmarks, 20) << frame;
    if (frame == 0) continue;
    EXPECT_GE(tracked.inliers, options.min_measurements) << frame;
    EXPECT_LT(tracked.rms_px, 0.5) << frame;
    const Eigen::Vector3d error = tracked.world_from_camera.translation - truth.translation;
    EXPECT_LT(error.norm(), 2e-3) << frame;
    const Eigen::Quaterniond turn_error = truth.rotation.conjugate() * tracked.world_from_camera.rotation;
    const Eigen::AngleAxisd turn(turn_error);
    EXPECT_LT(turn.angle() * 180 / M_PI, 0.15) << frame;
    // Chi-square, 3 degrees of freedom, 99.9 %; the rotation error as the
    // filter's (on the right, in the camera frame).
    const Eigen::Matrix<double, 12, 12> covariance = filter.motionCovariance();
    const Eigen::Vector3d rotation_error = turn.angle() * turn.axis();
    EXPECT_LT(error.dot(covariance.topLeftCorner<3, 3>().ldlt().solve(error)), 16.27) << frame;
    EXPECT_LT(rotation_error.dot(covariance.block<3, 3>(3, 3).ldlt().solve(rotation_error)), 16.27) << frame;
  }
  EXPECT_EQ(filter.framePoses().size(), 8u);
  EXPECT_FALSE(filter.map().empty());
}

// A black frame measures nothing: it is flagged lost with the predicted
// pose, and the next frame is measured again (relocalised) from the
// prediction over both intervals.
TEST(EkfSlam, FlagsABlackFrameLostAndRelocalisesOnTheNext) {
  const PlateStereo scene;
  const ImageSize& size = scene.rig.left.imageSize();
  const cv::Mat3b black(size.height, size.width, cv::Vec3b(0, 0, 0));
  EkfSlam filter;
  for (int frame = 0; frame < 7; ++frame) {
    const double t = 0.1 * frame;
    StereoFeatures features =
        frame == 4 ? detectStereoFeatures(black, black, scene.search) : scene.featuresAt(poseAt(t));
    const TrackedFrame tracked = filter.track(std::move(features), scene.rig, t).tracked;
    const TrackingStatus expected = frame == 4   ? TrackingStatus::kLost
                                    : frame == 5 ? TrackingStatus::kRelocalised
                                                 : TrackingStatus::kTracked;
    EXPECT_EQ(tracked.status, expected) << frame;
    EXPECT_EQ(tracked.segment, 0) << frame;
    if (frame == 4) continue;
    EXPECT_LT((tracked.world_from_camera.translation - poseAt(t).translation).norm(), 2e-3) << frame;
  }
}

// A duplicated timestamp (the images move on, the clock does not) is
// tracked, not lost; and a stretch of bare paint starts a new segment on
// the first frame with landmarks again.
TEST(EkfSlam, TracksOverADuplicatedTimestampAndStartsANewSegmentAfterBarePaint) {
  const PlateStereo scene;
  const ImageSize& size = scene.rig.left.imageSize();
  const cv::Mat3b bare(size.height, size.width, cv::Vec3b(128, 128, 128));
  EkfSlam filter;
  const std::vector<double> steps = {0, 1, 2, 3, 4, -1, -1, -1, -1, 20, 21};  // -1: bare paint
  const std::vector<double> stamps = {0, 0.1, 0.2, 0.2, 0.4, 0.5, 0.6, 0.7, 0.8, 2.0, 2.1};
  std::vector<TrackedFrame> tracked;
  for (size_t k = 0; k < steps.size(); ++k) {
    StereoFeatures features =
        steps[k] < 0 ? detectStereoFeatures(bare, bare, scene.search) : scene.featuresAt(poseAt(0.1 * steps[k]));
    tracked.push_back(filter.track(std::move(features), scene.rig, stamps[k]).tracked);
  }
  for (int frame : {1, 2, 3, 4}) {
    EXPECT_EQ(tracked[frame].status, TrackingStatus::kTracked) << frame;
    EXPECT_LT((tracked[frame].world_from_camera.translation - poseAt(0.1 * steps[frame]).translation).norm(), 2e-3)
        << frame;
  }
  for (int frame : {5, 6, 7, 8}) EXPECT_EQ(tracked[frame].status, TrackingStatus::kLost) << frame;
  EXPECT_EQ(tracked[8].segment, 0);
  EXPECT_EQ(tracked[9].segment, 1);
  EXPECT_TRUE(tracked[9].keyframe);
  EXPECT_EQ(tracked[10].status, TrackingStatus::kTracked);
  EXPECT_EQ(tracked[10].segment, 1);
  const Eigen::Vector3d moved = tracked[10].world_from_camera.translation - tracked[9].world_from_camera.translation;
  const Eigen::Vector3d truth = poseAt(2.1).translation - poseAt(2.0).translation;
  EXPECT_LT((tracked[9].world_from_camera.rotation.conjugate() * moved -
             poseAt(2.0).rotation.conjugate() * truth).norm(),
            2e-3);
}

}  // namespace
}  // namespace hullmap
