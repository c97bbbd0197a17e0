// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/motion_estimation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "rig/default_rig.h"
#include "support/speckled_plate.h"

namespace hullmap {
namespace {

using testing_support::SpeckledPlate;

// The features of the rig at world_from_left, looking at the plate.
StereoFeatures featuresAt(const StereoRig& rig, const StereoSearch& search, const SpeckledPlate& plate,
                          const RigidTransform& world_from_left) {
  static const PixelRays left_rays(rig.left, Channel::kGreen), right_rays(rig.right, Channel::kGreen);
  return detectStereoFeatures(plate.image(left_rays, world_from_left),
                              plate.image(right_rays, world_from_left * rig.right_from_left.inverse()), search);
}

TEST(MotionEstimation, FindsTheRigsMotionBetweenTwoViewsOfAPlate) {
  const StereoRig rig = defaultRig();
  const PseudoRectification rectification(rig);
  const EpipolarCurves curves(rectification);
  const StereoSearch search(curves);
  const SpeckledPlate plate(0.6);
  const RigidTransform first;
  RigidTransform second;  // 6 cm along the plate, nearer by 5 mm, turned by a degree
  second.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 180, Eigen::Vector3d(0.3, 1, 0.2).normalized()));
  second.translation = Eigen::Vector3d(0.06, 0.01, 0.005);
  const StereoFeatures earlier = featuresAt(rig, search, plate, first);
  const StereoFeatures later = featuresAt(rig, search, plate, second);
  const MotionEstimate estimate = estimateMotion(earlier, later, rig, {}, 1);
  ASSERT_TRUE(estimate.found);
  EXPECT_GT(estimate.inliers, 100);
  EXPECT_LT(estimate.rms_px, 0.3);
  // earlier_from_later is the second pose in the first's frame.
  EXPECT_LT((estimate.earlier_from_later.translation - second.translation).norm(), 3e-4);
  EXPECT_LT(estimate.earlier_from_later.rotation.angularDistance(second.rotation) * 180 / M_PI, 0.02);
}

TEST(MotionEstimation, MatchesNearWhereAnImageShiftPutsTheLandmarks) {
  const StereoRig rig = defaultRig();
  const PseudoRectification rectification(rig);
  const EpipolarCurves curves(rectification);
  const StereoSearch search(curves);
  const SpeckledPlate plate(0.6);
  RigidTransform below;  // the next transect, 25 cm down
  below.translation = Eigen::Vector3d(0.01, 0.25, 0.002);
  const StereoFeatures earlier = featuresAt(rig, search, plate, {});
  const StereoFeatures later = featuresAt(rig, search, plate, below);
  // Roughly how far the image moved (image_shift_test.cpp: 249 px down).
  const MotionEstimate estimate = estimateMotion(earlier, later, rig, {}, 1, Eigen::Vector2d(-10, -250));
  ASSERT_TRUE(estimate.found);
  EXPECT_GT(estimate.inliers, 50);
  EXPECT_LT((estimate.earlier_from_later.translation - below.translation).norm(), 5e-4);
  // A wrong guess, half a view off, pairs nothing.
  EXPECT_FALSE(estimateMotion(earlier, later, rig, {}, 1, Eigen::Vector2d(300, 250)).found);
}

TEST(MotionEstimation, FindsNoMotionBetweenUnrelatedViews) {
  const StereoRig rig = defaultRig();
  const PseudoRectification rectification(rig);
  const EpipolarCurves curves(rectification);
  const StereoSearch search(curves);
  // Two plates of unrelated paint: the same noise far apart on one plate.
  const SpeckledPlate plate(0.6);
  RigidTransform elsewhere;
  elsewhere.translation = Eigen::Vector3d(5, 3, 0);
  const MotionEstimate estimate =
      estimateMotion(featuresAt(rig, search, plate, {}), featuresAt(rig, search, plate, elsewhere), rig, {}, 1);
  EXPECT_FALSE(estimate.found);
}

}  // namespace
}  // namespace hullmap
