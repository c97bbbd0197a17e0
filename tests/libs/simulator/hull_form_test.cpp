// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/hull_form.h"

#include <gtest/gtest.h>

#include <random>

namespace hullmap {
namespace {

const HullForm kHull{30.0, 6.0, 5.0, 1.5};

TEST(HullForm, HitsEachPartOfTheSectionWhereGeometrySaysSo) {
  const auto side = intersectHull(kHull, {5, 8, -2}, {0, -1, 0});
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->distance, 2.0, 1e-15);
  EXPECT_NEAR(side->s, 2.0, 1e-15);
  EXPECT_EQ(side->normal, Eigen::Vector3d::UnitY());

  const auto bottom = intersectHull(kHull, {5, 2, -8}, {0, 0, 1});
  ASSERT_TRUE(bottom);
  EXPECT_NEAR(bottom->point.z(), -5.0, 1e-15);
  EXPECT_NEAR(bottom->s, kHull.sideLength() + kHull.bilgeLength() + (4.5 - 2.0), 1e-12);

  // Straight at the bilge's centre, 45 degrees down and in.
  const Eigen::Vector3d direction = Eigen::Vector3d(0, -1, 1).normalized();
  const Eigen::Vector3d origin = Eigen::Vector3d(7, 4.5, -3.5) - 3.0 * direction;
  const auto bilge = intersectHull(kHull, origin, direction);
  ASSERT_TRUE(bilge);
  EXPECT_NEAR(bilge->s, kHull.sideLength() + 1.5 * M_PI / 4, 1e-12);
  EXPECT_NEAR(bilge->distance, 3.0 - 1.5, 1e-12);
  EXPECT_NEAR((bilge->normal + direction).norm(), 0, 1e-12);
}

TEST(HullForm, SurfaceCoordinatesRoundTripThroughRays) {
  std::mt19937_64 random(4);
  std::uniform_real_distribution<double> x(0.5, 29.5), s(0.01, kHull.sectionLength() - 0.01);
  std::normal_distribution<double> wobble(0.0, 0.3);
  double worst = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const double x0 = x(random), s0 = s(random);
    const Eigen::Vector3d point = kHull.pointAt(x0, s0);
    const Eigen::Vector3d normal = kHull.normalAt(s0);
    Eigen::Vector3d tilt(wobble(random), wobble(random), wobble(random));
    tilt -= tilt.dot(normal) * normal;
    const Eigen::Vector3d origin = point + 0.8 * (normal + 0.5 * tilt);
    const Eigen::Vector3d direction = (point - origin).normalized();
    const std::optional<HullHit> hit = intersectHull(kHull, origin, direction);
    ASSERT_TRUE(hit) << "x " << x0 << " s " << s0;
    // The section is convex: a ray from the water side of a surface point
    // meets no other part of the hull before it.
    worst = std::max(worst, (hit->point - point).norm());
    EXPECT_NEAR(hit->s, s0, 1e-9);
    EXPECT_NEAR(hit->x, x0, 1e-9);
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(HullForm, TheSectionIsContinuous) {
  for (double s : {kHull.sideLength(), kHull.sideLength() + kHull.bilgeLength()}) {
    EXPECT_NEAR((kHull.pointAt(3, s - 1e-9) - kHull.pointAt(3, s + 1e-9)).norm(), 0, 1e-8);
    EXPECT_NEAR((kHull.normalAt(s - 1e-9) - kHull.normalAt(s + 1e-9)).norm(), 0, 1e-8);
  }
  EXPECT_NEAR(kHull.pointAt(0, kHull.sectionLength()).y(), 0.0, 1e-12);  // the bottom ends at the centreline
}

TEST(HullForm, MissesWhatIsNotThere) {
  EXPECT_FALSE(intersectHull(kHull, {5, 8, -2}, {0, 1, 0}));    // looking away
  EXPECT_FALSE(intersectHull(kHull, {-3, 8, -2}, {0, -1, 0}));   // beyond the bow
  EXPECT_FALSE(intersectHull(kHull, {5, 8, 2}, {0, -1, 0}));     // above the waterline
  EXPECT_FALSE(intersectHull(kHull, {5, 3, -2}, {0, 1, 0}));     // from inside the hull
  EXPECT_TRUE(kHull.problem().empty());
  const HullForm too_round{30, 6, 5, 7};  // a bilge wider than the draft
  EXPECT_FALSE(too_round.problem().empty());
}

TEST(HullForm, LocatesPointsNearEachPartBackOnTheSurface) {
  std::mt19937_64 random(9);
  std::uniform_real_distribution<double> x(0.5, 29.5), s(0.01, kHull.sectionLength() - 0.01), height(-0.05, 0.05);
  for (int trial = 0; trial < 20000; ++trial) {
    const double x0 = x(random), s0 = s(random), h0 = height(random);
    const SurfaceLocation location = locateOnHull(kHull, kHull.pointAt(x0, s0) + h0 * kHull.normalAt(s0));
    ASSERT_NEAR(location.x, x0, 1e-12);
    ASSERT_NEAR(location.s, s0, 1e-9) << "height " << h0;
    ASSERT_NEAR(location.height, h0, 1e-12);
    // The tangent is the derivative of the surface point along s.
    const Eigen::Vector3d slope = (kHull.pointAt(x0, s0 + 1e-6) - kHull.pointAt(x0, s0 - 1e-6)) / 2e-6;
    if (std::abs(s0 - kHull.sideLength()) > 1e-5 && std::abs(s0 - kHull.sideLength() - kHull.bilgeLength()) > 1e-5) {
      ASSERT_NEAR((slope - kHull.sectionTangentAt(s0)).norm(), 0, 1e-6);
    }
  }
}

TEST(HullForm, AnOffsetHullLiesAtTheOffsetAlongTheNormal) {
  const HullForm outer = kHull.offsetBy(0.01);
  for (double s : {1.0, kHull.sideLength() + 1.0, kHull.sectionLength() - 1.0}) {
    const Eigen::Vector3d point = kHull.pointAt(7, s) + 0.01 * kHull.normalAt(s);
    EXPECT_NEAR(locateOnHull(outer, point).height, 0, 1e-12) << s;
  }
}

}  // namespace
}  // namespace hullmap
