// SPDX-License-Identifier: GPL-3.0-or-later
#include "stereo/perspective_rig.h"

#include <gtest/gtest.h>

#include "camera/perspective_approximation.h"
#include "rig/default_rig.h"
#include "stereo/pseudo_rectification.h"

namespace hullmap {
namespace {

constexpr double kFitM = 0.6;

// The worst distance, in pixels, between where the exact left camera and
// the perspective one see points on the plane z = depth_m.
double worstGapOnPlane(const StereoRig& exact, const StereoRig& perspective, double depth_m) {
  double worst = 0;
  for (double x = -0.5; x <= 0.5; x += 0.05) {
    for (double y = -0.35; y <= 0.35; y += 0.05) {
      const Eigen::Vector3d point(x * depth_m, y * depth_m, depth_m);
      const auto truth = exact.left.project(point, Channel::kGreen);
      const auto approximated = perspective.left.project(point, Channel::kGreen);
      if (truth && approximated) worst = std::max(worst, (*truth - *approximated).norm());
    }
  }
  return worst;
}

TEST(PerspectiveRig, ItsCamerasAreTheFittedPinholes) {
  const StereoRig exact = defaultRig();
  const StereoRig perspective = perspectiveRig(exact, kFitM);
  const PerspectiveApproximation fitted = PerspectiveApproximation::fit(exact.right, kFitM);
  int compared = 0;
  for (double x = -0.4; x <= 0.4; x += 0.1) {
    for (double depth : {0.3, 0.6, 2.0}) {
      const Eigen::Vector3d point(x * depth, 0.2 * x * depth, depth);
      const auto pinhole = fitted.project(point, Channel::kGreen);
      const auto camera = perspective.right.project(point, Channel::kGreen);
      ASSERT_EQ(pinhole.has_value(), camera.has_value());
      if (!pinhole) continue;
      EXPECT_LT((*pinhole - *camera).norm(), 1e-6);
      ++compared;
    }
  }
  EXPECT_GT(compared, 20);
  EXPECT_EQ(perspective.right_from_left.translation, exact.right_from_left.translation);
  EXPECT_FALSE(PseudoRectification(perspective, {}).refracts());
}

// Near its fitting plane the approximation follows the exact model; far
// from it the port's distance-dependent distortion shows.
TEST(PerspectiveRig, FollowsTheExactModelOnlyNearItsFittingPlane) {
  const StereoRig exact = defaultRig();
  const StereoRig perspective = perspectiveRig(exact, kFitM);
  const double at_fit = worstGapOnPlane(exact, perspective, kFitM);
  const double far = worstGapOnPlane(exact, perspective, 2.5);
  const double near = worstGapOnPlane(exact, perspective, 0.3);
  std::printf("worst gap at 0.3 m %.3f px, at the fit (%.1f m) %.3f px, at 2.5 m %.3f px\n", near, kFitM, at_fit, far);
  EXPECT_LT(at_fit, 0.5);
  EXPECT_GT(far, 3 * at_fit);
  EXPECT_GT(near, 3 * at_fit);
}

}  // namespace
}  // namespace hullmap
