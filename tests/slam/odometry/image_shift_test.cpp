// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/image_shift.h"

#include <gtest/gtest.h>

#include "features/stereo_features.h"
#include "rig/default_rig.h"
#include "support/speckled_plate.h"

namespace hullmap {
namespace {

using testing_support::SpeckledPlate;

cv::Mat1f luminance(const cv::Mat3b& image) {
  cv::Mat1f values;
  featureLuminance(image, 3.0).convertTo(values, CV_32F);
  return values;
}

// How far from where the shift puts the earlier view's centre the plate
// point seen there truly lands in the later view. (One zoom and shift
// cannot follow the port's distortion across the view: points moved a
// third of it are off by up to 60 px; the motion estimation turns them
// into a motion of the exact model for that.)
double centreGuessErrorPx(const ImageShift& shift, const StereoRig& rig, const SpeckledPlate& plate,
                          const RigidTransform& world_from_later) {
  const ImageSize& size = rig.left.imageSize();
  const Eigen::Vector2d centre(0.5 * size.width, 0.5 * size.height);
  const std::optional<Ray> ray = rig.left.backproject(centre, Channel::kGreen);
  const std::optional<Eigen::Vector2d> moved =
      rig.left.project(world_from_later.inverse() * plate.hit(*ray, {}), Channel::kGreen);
  return moved ? (shift(centre) - *moved).norm() : INFINITY;
}

TEST(ImageShift, FindsAJumpToTheNextTransect) {
  const StereoRig rig = defaultRig();
  const PixelRays rays(rig.left, Channel::kGreen);
  const SpeckledPlate plate(0.6);
  RigidTransform below;  // 25 cm down the plate: a third of the view
  below.translation = Eigen::Vector3d(0.01, 0.25, 0);
  const cv::Mat1f earlier = luminance(plate.image(rays, {})), later = luminance(plate.image(rays, below));
  const std::optional<ImageShift> shift = imageShift(earlier, later);
  ASSERT_TRUE(shift);
  EXPECT_NEAR(shift->zoom, 1.0, 1e-9);
  EXPECT_LT(centreGuessErrorPx(*shift, rig, plate, below), 24.0) << shift->shift.transpose();
}

// The next transect nearer the hull (0.6 to 0.45 m): its view is a third
// larger.
TEST(ImageShift, FindsTheZoomWhenTheHullComesNearer) {
  const StereoRig rig = defaultRig();
  const PixelRays rays(rig.left, Channel::kGreen);
  const SpeckledPlate plate(0.6);
  RigidTransform nearer;
  nearer.translation = Eigen::Vector3d(0.01, 0.2, 0.15);
  const cv::Mat1f earlier = luminance(plate.image(rays, {})), later = luminance(plate.image(rays, nearer));
  const std::optional<ImageShift> shift = imageShift(earlier, later);
  ASSERT_TRUE(shift);
  EXPECT_GT(shift->zoom, 1.2);
  EXPECT_LT(centreGuessErrorPx(*shift, rig, plate, nearer), 30.0) << shift->zoom << " " << shift->shift.transpose();
}

TEST(ImageShift, TrustsNoPeakBetweenUnrelatedOrBlankViews) {
  const cv::Mat1f blank(768, 1024, 80.0f);
  EXPECT_FALSE(imageShift(blank, blank));
  EXPECT_FALSE(imageShift(blank, cv::Mat1f(100, 100, 80.0f)));
}

}  // namespace
}  // namespace hullmap
