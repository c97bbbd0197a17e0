// SPDX-License-Identifier: GPL-3.0-or-later
#include "features/stereo_features.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "support/plate_stereo.h"

namespace hullmap {
namespace {

using testing_support::PlateStereo;

TEST(StereoFeatures, TriangulatesCornersOfAPlateWhereItLies) {
  const PlateStereo scene;
  const StereoRig& rig = scene.rig;
  const RigidTransform world_from_left;  // the world is the left camera's frame
  const StereoFeatures features = scene.featuresAt(world_from_left);

  ASSERT_GT(features.size(), 1000u);
  EXPECT_GT(features.size(), 0.6 * features.corners) << "most corners are found along their curves";
  EXPECT_EQ(features.descriptors.rows, static_cast<int>(features.size()));
  // Each point against where its left pixel's water ray meets the plate.
  std::vector<double> errors;
  for (size_t k = 0; k < features.size(); ++k) {
    const std::optional<Ray> ray = rig.left.backproject(features.left_pixels[k], Channel::kGreen);
    ASSERT_TRUE(ray);
    errors.push_back((features.points[k] - scene.plate.hit(*ray, world_from_left)).norm());
    // The covariance is mostly along the ray: depth is what stereo knows least.
    EXPECT_GT(features.covariances[k](2, 2), features.covariances[k](0, 0));
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.0005) << "median error";
  EXPECT_LT(errors[errors.size() * 95 / 100], 0.002) << "95th percentile";
}

// The port's dispersion fringes red and blue about green, more the farther
// out in the view and differently in the two cameras (a point lies farther
// out in one than in the other). The model traces green, so the partners
// are matched in green: the depths come out as unbiased as in grey.
TEST(StereoFeatures, TheColourFringesOfThePortsDoNotBiasTheDepths) {
  const PlateStereo scene;
  const StereoRig& rig = scene.rig;
  const RigidTransform world_from_left;
  const RigidTransform world_from_right = rig.right_from_left.inverse();
  const PixelRays left_red(rig.left, Channel::kRed), left_blue(rig.left, Channel::kBlue);
  const PixelRays right_red(rig.right, Channel::kRed), right_blue(rig.right, Channel::kBlue);
  const cv::Mat3b left = scene.plate.colourImage(left_red, scene.left_rays, left_blue, world_from_left);
  const cv::Mat3b right = scene.plate.colourImage(right_red, scene.right_rays, right_blue, world_from_right);
  const StereoFeatures features = detectStereoFeatures(left, right, scene.search);
  ASSERT_GT(features.size(), 1000u);
  // Signed along the view: the landmark's depth against the plate's where
  // its left pixel's green ray meets it.
  std::vector<double> depth_errors;
  for (size_t k = 0; k < features.size(); ++k) {
    const std::optional<Ray> ray = rig.left.backproject(features.left_pixels[k], Channel::kGreen);
    ASSERT_TRUE(ray);
    depth_errors.push_back(features.points[k].z() - scene.plate.hit(*ray, world_from_left).z());
  }
  std::sort(depth_errors.begin(), depth_errors.end());
  EXPECT_LT(std::abs(depth_errors[depth_errors.size() / 2]), 2e-5) << "median, m";
  EXPECT_LT(depth_errors[depth_errors.size() * 95 / 100] - depth_errors[depth_errors.size() * 5 / 100], 0.002)
      << "5th to 95th percentile, m";
}

TEST(StereoFeatures, FindsNothingInABlankViewAndRefusesWrongSizes) {
  const PlateStereo scene;
  const ImageSize& size = scene.rig.left.imageSize();
  const cv::Mat3b blank(size.height, size.width, cv::Vec3b(40, 60, 50));
  EXPECT_EQ(detectStereoFeatures(blank, blank, scene.search).size(), 0u);
  EXPECT_THROW(detectStereoFeatures(cv::Mat3b(100, 100), blank, scene.search), InputError);
}

}  // namespace
}  // namespace hullmap
