// SPDX-License-Identifier: GPL-3.0-or-later
#include "atlas/page_sampling.h"

#include <gtest/gtest.h>

namespace hullmap {
namespace {

// A 4 x 4 page whose texel (x, y) has blue 10 x, green 10 y, red 100 + x + y.
cv::Mat3b rampPage() {
  cv::Mat3b page(4, 4);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 4; ++x) page(y, x) = cv::Vec3b(10 * x, 10 * y, 100 + x + y);
  }
  return page;
}

TEST(PageSampling, GivesATexelsOwnColourAtItsCentre) {
  const cv::Mat3b page = rampPage();
  // Texel (1, 2)'s centre lies at uv ((1 + 0.5) / 4, (2 + 0.5) / 4).
  const std::optional<Eigen::Vector3f> colour = pageColourAt(page, Eigen::Vector2f(1.5f / 4, 2.5f / 4));
  ASSERT_TRUE(colour);
  EXPECT_NEAR((*colour)[0], 10, 1e-4);
  EXPECT_NEAR((*colour)[1], 20, 1e-4);
  EXPECT_NEAR((*colour)[2], 103, 1e-4);
}

TEST(PageSampling, BlendsNeighbouringTexelsBilinearly) {
  const cv::Mat3b page = rampPage();
  // A quarter of the way from texel (1, 1) to (2, 1), three quarters from
  // row 1 to row 2: the ramps there.
  const std::optional<Eigen::Vector3f> colour = pageColourAt(page, Eigen::Vector2f(1.75f / 4, 2.25f / 4));
  ASSERT_TRUE(colour);
  EXPECT_NEAR((*colour)[0], 12.5, 1e-4);
  EXPECT_NEAR((*colour)[1], 17.5, 1e-4);
  EXPECT_NEAR((*colour)[2], 100 + 1.25 + 1.75, 1e-4);
}

TEST(PageSampling, GivesNothingOffThePage) {
  const cv::Mat3b page = rampPage();
  EXPECT_FALSE(pageColourAt(page, Eigen::Vector2f(-0.2f, 0.5f)));
  EXPECT_FALSE(pageColourAt(page, Eigen::Vector2f(0.5f, 1.3f)));
}

TEST(PageSampling, InterpolatesAFacesUvsAtBarycentricCoordinates) {
  TexturePage page;
  page.uvs = {{0.9f, 0.9f}, {0.1f, 0.2f}, {0.5f, 0.2f}, {0.1f, 0.8f}};
  page.faces = {{0, 0, 0}, {1, 2, 3}};
  EXPECT_EQ(uvAt(page, 1, Eigen::Vector3f(1, 0, 0)), page.uvs[1]);
  EXPECT_EQ(uvAt(page, 1, Eigen::Vector3f(0, 0, 1)), page.uvs[3]);
  const Eigen::Vector2f mixed = uvAt(page, 1, Eigen::Vector3f(0.5f, 0.25f, 0.25f));
  EXPECT_NEAR(mixed.x(), 0.5 * 0.1 + 0.25 * 0.5 + 0.25 * 0.1, 1e-6);
  EXPECT_NEAR(mixed.y(), 0.5 * 0.2 + 0.25 * 0.2 + 0.25 * 0.8, 1e-6);
}

}  // namespace
}  // namespace hullmap
