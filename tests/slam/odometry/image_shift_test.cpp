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

TEST(ImageShift, FindsAJumpToTheNextTransect) {
  const StereoRig rig = defaultRig();
  const PixelRays rays(rig.left, Channel::kGreen);
  const SpeckledPlate plate(0.6);
  RigidTransform below;  // 25 cm down the plate: a third of the view
  below.translation = Eigen::Vector3d(0.01, 0.25, 0);
  const cv::Mat1f earlier = luminance(plate.image(rays, {})), later = luminance(plate.image(rays, below));
  // Where the plate point at the image's centre moves to.
  const ImageSize& size = rig.left.imageSize();
  const Eigen::Vector2d centre(0.5 * size.width, 0.5 * size.height);
  const std::optional<Ray> ray = rig.left.backproject(centre, Channel::kGreen);
  ASSERT_TRUE(ray);
  const Eigen::Vector3d point = plate.hit(*ray, {});
  const std::optional<Eigen::Vector2d> moved = rig.left.project(below.inverse() * point, Channel::kGreen);
  ASSERT_TRUE(moved);
  const std::optional<Eigen::Vector2d> shift = imageShift(earlier, later);
  ASSERT_TRUE(shift);
  // One shift for a view the port magnifies less at its edges than at its
  // centre (here 249 px where the centre moves 266): close enough for the
  // guided match, which looks 48 px round it.
  EXPECT_LT((*shift - (*moved - centre)).norm(), 24.0) << shift->transpose() << " vs " << (*moved - centre).transpose();
}

TEST(ImageShift, TrustsNoPeakBetweenUnrelatedOrBlankViews) {
  const cv::Mat1f blank(768, 1024, 80.0f);
  EXPECT_FALSE(imageShift(blank, blank));
  EXPECT_FALSE(imageShift(blank, cv::Mat1f(100, 100, 80.0f)));
}

}  // namespace
}  // namespace hullmap
