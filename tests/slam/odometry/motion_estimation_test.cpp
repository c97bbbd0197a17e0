// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/motion_estimation.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "support/plate_stereo.h"

namespace hullmap {
namespace {

using testing_support::PlateStereo;

TEST(MotionEstimation, FindsTheRigsMotionBetweenTwoViewsOfAPlate) {
  const PlateStereo scene;
  const RigidTransform first;
  RigidTransform second;  // 6 cm along the plate, nearer by 5 mm, turned by a degree
  second.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 180, Eigen::Vector3d(0.3, 1, 0.2).normalized()));
  second.translation = Eigen::Vector3d(0.06, 0.01, 0.005);
  const StereoFeatures earlier = scene.featuresAt(first);
  const StereoFeatures later = scene.featuresAt(second);
  const MotionEstimate estimate = estimateMotion(earlier, later, scene.rig, {}, 1);
  ASSERT_TRUE(estimate.found);
  EXPECT_GT(estimate.inliers, 100);
  EXPECT_LT(estimate.rms_px, 0.3);
  // earlier_from_later is the second pose in the first's frame.
  EXPECT_LT((estimate.earlier_from_later.translation - second.translation).norm(), 3e-4);
  EXPECT_LT(estimate.earlier_from_later.rotation.angularDistance(second.rotation) * 180 / M_PI, 0.02);
}

TEST(MotionEstimation, MatchesNearWhereAnImageShiftPutsTheLandmarks) {
  const PlateStereo scene;
  RigidTransform below;  // the next transect, 25 cm down
  below.translation = Eigen::Vector3d(0.01, 0.25, 0.002);
  const StereoFeatures earlier = scene.featuresAt({});
  const StereoFeatures later = scene.featuresAt(below);
  // Roughly how far the image moved (image_shift_test.cpp: 249 px down).
  const MotionEstimate estimate = estimateMotion(earlier, later, scene.rig, {}, 1, ImageShift{1, Eigen::Vector2d::Zero(), Eigen::Vector2d(-10, -250)});
  ASSERT_TRUE(estimate.found);
  EXPECT_GT(estimate.inliers, 50);
  EXPECT_LT((estimate.earlier_from_later.translation - below.translation).norm(), 5e-4);
  // A wrong guess, half a view off, pairs nothing.
  EXPECT_FALSE(estimateMotion(earlier, later, scene.rig, {}, 1, ImageShift{1, Eigen::Vector2d::Zero(), Eigen::Vector2d(300, 250)}).found);
}

// The next transect 15 cm nearer the hull: a third larger, which the
// image's zoom and shift guess and the exact model carries to the view's
// edges.
TEST(MotionEstimation, MatchesAcrossTheZoomOfANearerTransect) {
  const PlateStereo scene;
  RigidTransform nearer;
  nearer.translation = Eigen::Vector3d(0.01, 0.2, 0.15);
  const StereoFeatures earlier = scene.featuresAt({});
  const StereoFeatures later = scene.featuresAt(nearer);
  const std::optional<ImageShift> shift = imageShift(earlier.left_image, later.left_image);
  ASSERT_TRUE(shift);
  const MotionEstimate estimate = estimateMotion(earlier, later, scene.rig, {}, 1, shift);
  ASSERT_TRUE(estimate.found);
  EXPECT_GT(estimate.inliers, 50);
  EXPECT_LT((estimate.earlier_from_later.translation - nearer.translation).norm(), 5e-4);
}

TEST(MotionEstimation, FindsNoMotionBetweenUnrelatedViews) {
  // Two plates of unrelated paint: the same noise far apart on one plate.
  const PlateStereo scene;
  RigidTransform elsewhere;
  elsewhere.translation = Eigen::Vector3d(5, 3, 0);
  const MotionEstimate estimate =
      estimateMotion(scene.featuresAt({}), scene.featuresAt(elsewhere), scene.rig, {}, 1);
  EXPECT_FALSE(estimate.found);
}

}  // namespace
}  // namespace hullmap
