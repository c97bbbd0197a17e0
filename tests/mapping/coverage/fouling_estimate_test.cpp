// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/fouling_estimate.h"

#include <gtest/gtest.h>

namespace hullmap {
namespace {

TEST(FoulingEstimate, CountsThePointsNotThePaintsColourPerRegion) {
  // Two squares of a known hull's side: x 2-3 m with 20 % green algae on
  // red paint, x 5-6 m with 3 % white shells; a blue-black paint would
  // do as well, since the paint is the commonest colour, whatever it is.
  HullDescription hull;
  const SurfaceFrame frame = SurfaceFrame::ofHull(hull);
  std::vector<FusedPoint> cloud;
  const auto add = [&](double x, double s, std::array<std::uint8_t, 3> rgb) {
    FusedPoint point;
    point.position = (hull.form.pointAt(x, s) + 0.001 * hull.form.normalAt(s)).cast<float>();
    point.rgb = rgb;
    cloud.push_back(point);
  };
  for (int i = 0; i < 1000; ++i) {
    const double u = (i % 40 + 0.5) / 40, v = (i / 40 + 0.5) / 25;
    const std::uint8_t shade = static_cast<std::uint8_t>(90 + i % 7);  // paint in slightly varying light
    add(2 + u, 1 + v, i % 5 == 0 ? std::array<std::uint8_t, 3>{30, 80, 25} : std::array<std::uint8_t, 3>{shade, 40, 35});
    add(5 + u, 1 + v, i % 100 < 3 ? std::array<std::uint8_t, 3>{190, 185, 170} : std::array<std::uint8_t, 3>{shade, 40, 35});
  }
  const FoulingEstimate estimate = estimateFouling(cloud, frame);
  EXPECT_NEAR(estimate.paint_red, 0.55, 0.03);
  const RegionFouling& algae = estimate.regions.at(frame.regionAt({2.5, 1.5}));
  const RegionFouling& shells = estimate.regions.at(frame.regionAt({5.5, 1.5}));
  EXPECT_EQ(algae.points, 1000);
  EXPECT_NEAR(algae.coverPercent(), 20, 0.5);
  EXPECT_NEAR(shells.coverPercent(), 3, 0.5);
  EXPECT_EQ(levelOfFoulingOfCover(algae.coverPercent()), 4);
  EXPECT_EQ(levelOfFoulingOfCover(shells.coverPercent()), 2);
}

TEST(FoulingEstimate, RanksCoverByFloerlsBands) {
  EXPECT_EQ(levelOfFoulingOfCover(0.5), 1);
  EXPECT_EQ(levelOfFoulingOfCover(1), 2);
  EXPECT_EQ(levelOfFoulingOfCover(5), 2);
  EXPECT_EQ(levelOfFoulingOfCover(5.1), 3);
  EXPECT_EQ(levelOfFoulingOfCover(15), 3);
  EXPECT_EQ(levelOfFoulingOfCover(15.1), 4);
  EXPECT_EQ(levelOfFoulingOfCover(40), 4);
  EXPECT_EQ(levelOfFoulingOfCover(41), 5);
}

}  // namespace
}  // namespace hullmap
