// SPDX-License-Identifier: GPL-3.0-or-later
#include "stereo/epipolar_curves.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <random>

#include "rig/default_rig.h"
#include "support/rig_variants.h"

namespace hullmap {
namespace {

using Side = PseudoRectification::Side;

struct CurveCase {
  const char* name;
  double left_tilt_deg, right_tilt_deg;
};
void PrintTo(const CurveCase& c, std::ostream* out) { *out << c.name; }

class CurveModel : public ::testing::TestWithParam<CurveCase> {};

// The compact model against the exact curves, at pixels between its nodes
// and depths between its samples, over the whole working range: the bend
// within 0.05 px (the bound), the depth within 0.1 % (and the
// exact depth back to where it started). Pixels whose match leaves the
// right image are left out.
TEST_P(CurveModel, ReproducesTheExactCurvesOverTheWorkingRange) {
  const CurveCase& c = GetParam();
  const PseudoRectification rectification(testing_support::defaultRigWithTiltedPorts(c.left_tilt_deg, c.right_tilt_deg, 0.005, 0.005));
  const auto start = std::chrono::steady_clock::now();
  const EpipolarCurves curves(rectification);
  const double fit_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> u(0, 1023), v(0, 767), inverse_depth(1 / 3.0, 1 / 0.3);
  double worst_bend_error = 0, largest_bend = 0, worst_depth_error = 0, worst_corner_bend = 0;
  int checked = 0;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Vector2d left(u(random), v(random));
    const double depth = 1 / inverse_depth(random);
    const std::optional<Eigen::Vector2d> right = curves.exactRightPixel(left, depth);
    if (!right || right->x() < 0 || right->x() > 1023 || right->y() < 0 || right->y() > 767) continue;
    if (!rectification.rawFromPseudo(Side::kLeft, left, Channel::kGreen)) continue;
    ++checked;
    const double disparity = left.x() - right->x(), bend = right->y() - left.y();
    const double bend_error = std::abs(curves.bend(left.x(), left.y(), disparity) - bend);
    worst_bend_error = std::max(worst_bend_error, bend_error);
    largest_bend = std::max(largest_bend, std::abs(bend));
    const bool corner = (left.x() < 200 || left.x() > 823) && (left.y() < 150 || left.y() > 617);
    if (corner) worst_corner_bend = std::max(worst_corner_bend, std::abs(bend));
    worst_depth_error = std::max(worst_depth_error, std::abs(curves.depth(left.x(), left.y(), disparity) / depth - 1));
    const std::optional<double> exact = curves.exactDepth(left, disparity);
    ASSERT_TRUE(exact) << left.transpose() << " at " << depth << " m";
    EXPECT_NEAR(*exact / depth, 1, 1e-6);
  }
  std::printf("%s: %d checks; largest bend %.3f px (%.3f px in the corners), model error %.4f px; depth model error "
              "%.4f %%; %zu bytes; fitted in %.2f s\n",
              c.name, checked, largest_bend, worst_corner_bend, worst_bend_error, 100 * worst_depth_error,
              curves.memoryBytes(), fit_s);
  EXPECT_GT(checked, 2000);
  EXPECT_LT(worst_bend_error, 0.05);
  EXPECT_LT(worst_depth_error, 1e-3);
  // The curves do bend (else the test would prove nothing), by less than a few pixels.
  EXPECT_GT(largest_bend, 0.2);
  EXPECT_LT(largest_bend, 5);
  EXPECT_LT(curves.memoryBytes(), 500u * 1024);
}

INSTANTIATE_TEST_SUITE_P(Ports, CurveModel,
                         ::testing::Values(CurveCase{"straight", 0, 0}, CurveCase{"tilted", 3, 2}),
                         [](const ::testing::TestParamInfo<CurveCase>& info) { return std::string(info.param.name); });

// At the reference distance the curves are rows; in air they are rows at
// every distance, and disparity is f b / z there.
TEST(EpipolarCurves, AreRowsAtTheReferenceDistanceAndInAir) {
  const PseudoRectification rectification(defaultRig());
  const EpipolarCurves curves(rectification);
  const RigidTransform left_from_rectified = rectification.rectifiedFromLeft().inverse();
  const Eigen::Vector3d point = left_from_rectified * Eigen::Vector3d(0.1, 0.1, rectification.referenceDistanceM());
  const Eigen::Vector2d left = *rectification.pseudoFromRaw(Side::kLeft, *rectification.rig().left.project(point, Channel::kGreen), Channel::kGreen);
  const Eigen::Vector2d right = *curves.exactRightPixel(left, point.z());
  EXPECT_NEAR(right.y(), left.y(), 1e-7);

  const PseudoRectification air_rectification(testing_support::inAir(defaultRig()));
  const EpipolarCurves air_curves(air_rectification);
  for (double depth : {0.3, 0.8, 2.9}) {
    const Eigen::Vector2d pixel(100, 650);
    const Eigen::Vector2d match = *air_curves.exactRightPixel(pixel, depth);
    EXPECT_NEAR(match.y(), pixel.y(), 1e-7) << depth;
    // z of the rectified frame is the left camera's z turned: compare in it.
    const std::optional<Ray> ray = air_rectification.rawWaterRay(Side::kLeft, *air_rectification.rawFromPseudo(Side::kLeft, pixel, Channel::kGreen), Channel::kGreen);
    const Eigen::Vector3d in_rectified = air_rectification.rectifiedFromLeft() * *ray->pointAtZ(depth);
    EXPECT_NEAR(pixel.x() - match.x(), air_rectification.focalPx() * air_rectification.baselineM() / in_rectified.z(), 1e-6);
    EXPECT_NEAR(air_curves.bend(pixel.x(), pixel.y(), pixel.x() - match.x()), 0, 1e-4);
  }
}

// In air nothing is fitted: the model is the pinhole's closed form, and it
// is exact wherever the match lies.
TEST(EpipolarCurves, InAirAreRowsInClosedFormExactEverywhere) {
  EXPECT_FALSE(EpipolarCurves(PseudoRectification(defaultRig())).areRows());
  const PseudoRectification rectification(testing_support::inAir(defaultRig()));
  const EpipolarCurves curves(rectification);
  ASSERT_TRUE(curves.areRows());
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(5, 5), Eigen::Vector2d(512, 384), Eigen::Vector2d(1000, 700)}) {
    for (double depth : {0.3, 0.8, 2.9}) {
      const std::optional<Eigen::Vector2d> match = curves.exactRightPixel(pixel, depth);
      ASSERT_TRUE(match);
      const double disparity = pixel.x() - match->x();
      EXPECT_NEAR(curves.depth(pixel.x(), pixel.y(), disparity), depth, 1e-9 * depth) << pixel.transpose();
      EXPECT_EQ(curves.bend(pixel.x(), pixel.y(), disparity), 0);
    }
  }
}

}  // namespace
}  // namespace hullmap
