// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/fouling_estimate.h"

#include <gtest/gtest.h>

namespace hullmap {
namespace {

TEST(FoulingEstimate, CountsOrganismsButNotSlimePrimerOrShadePerRegion) {
  // Three squares of a known hull's side, their paint as the demo dive's
  // camera sees red antifouling under water, in slightly varying light:
  // x 2-3 m with 20 % green algae and 30 % slime-tinted paint, x 5-6 m
  // with 3 % white shells and 10 % grey primer where the paint has worn,
  // x 7-8 m with 40 % of the paint in shadow. Slime, primer and shadow
  // are not macrofouling: the slime is tinted but darker, the primer off
  // the paint's colour but no brighter, the shadow the paint's colour.
  HullDescription hull;
  const SurfaceFrame frame = SurfaceFrame::ofHull(hull);
  std::vector<FusedPoint> cloud;
  const auto add = [&](double x, double s, std::array<std::uint8_t, 3> rgb) {
    FusedPoint point;
    point.position = (hull.form.pointAt(x, s) + 0.001 * hull.form.normalAt(s)).cast<float>();
    point.rgb = rgb;
    cloud.push_back(point);
  };
  const auto paint = [](int i, double light = 1) {
    const double shade = light * (1 + 0.02 * (i % 7 - 3));
    return std::array<std::uint8_t, 3>{static_cast<std::uint8_t>(85 * shade), static_cast<std::uint8_t>(58 * shade),
                                       static_cast<std::uint8_t>(47 * shade)};
  };
  const std::array<std::uint8_t, 3> algae{50, 89, 52}, slime{60, 60, 40}, shell{103, 109, 96}, primer{72, 77, 67};
  for (int i = 0; i < 1000; ++i) {
    const double u = (i % 40 + 0.5) / 40, v = (i / 40 + 0.5) / 25;
    add(2 + u, 1 + v, i % 10 < 2 ? algae : i % 10 < 5 ? slime : paint(i));
    add(5 + u, 1 + v, i % 100 < 3 ? shell : i % 100 < 13 ? primer : paint(i));
    add(7 + u, 1 + v, paint(i, i % 10 < 4 ? 0.5 : 1));
  }
  const FoulingEstimate estimate = estimateFouling(cloud, frame);
  EXPECT_NEAR(estimate.paint_red, 0.445, 0.011);
  EXPECT_NEAR(estimate.paint_green, 0.305, 0.011);
  EXPECT_NEAR(estimate.paint_brightness, 190, 6);
  const RegionFouling& algae_region = estimate.regions.at(frame.regionAt({2.5, 1.5}));
  const RegionFouling& shell_region = estimate.regions.at(frame.regionAt({5.5, 1.5}));
  const RegionFouling& shaded_region = estimate.regions.at(frame.regionAt({7.5, 1.5}));
  EXPECT_EQ(algae_region.points, 1000);
  EXPECT_DOUBLE_EQ(algae_region.coverPercent(), 20);
  EXPECT_DOUBLE_EQ(shell_region.coverPercent(), 3);
  EXPECT_DOUBLE_EQ(shaded_region.coverPercent(), 0);
  EXPECT_EQ(levelOfFoulingOfCover(algae_region.coverPercent()), 4);
  EXPECT_EQ(levelOfFoulingOfCover(shell_region.coverPercent()), 2);
  // A plain colour distance, as the estimate was first made, counts the
  // slime and the primer too.
  FoulingEstimateOptions colour_alone;
  colour_alone.organism_tint = colour_alone.colour_distance;
  const FoulingEstimate by_colour = estimateFouling(cloud, frame, colour_alone);
  EXPECT_DOUBLE_EQ(by_colour.regions.at(frame.regionAt({2.5, 1.5})).coverPercent(), 50);
  EXPECT_DOUBLE_EQ(by_colour.regions.at(frame.regionAt({5.5, 1.5})).coverPercent(), 13);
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
