// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/colour_steps.h"

#include <gtest/gtest.h>

#include "support/charted_plate.h"

namespace hullmap {
namespace {

using testing_support::appendChart;

constexpr int kTexels = 8;  // a 5 cm square's texels

TEST(ColourSteps, MeasuresTheStepAcrossASeamBetweenChartsOfUniformColour) {
  // A plate of 8 x 8 squares split down its middle into two charts, 40
  // grey levels apart, and a chart elsewhere with no neighbour.
  TexturedMesh model;
  TexturePage& page = model.pages.emplace_back();
  page.image = cv::Mat3b(128, 128, cv::Vec3b(0, 0, 0));
  appendChart(page, 0, 4, 0, 8, {4, 4}, kTexels, cv::Vec3b(100, 100, 100));
  appendChart(page, 4, 8, 0, 8, {44, 4}, kTexels, cv::Vec3b(140, 140, 140));
  appendChart(page, 0, 4, 0, 4, {88, 4}, kTexels, cv::Vec3b(60, 60, 60), 10.0f);
  const ColourSteps steps = colourSteps(model, weldModel(model));
  EXPECT_EQ(steps.seam_samples, 8 * kTexels) << "one a texel along the 8 edges of the seam";
  EXPECT_NEAR(steps.seam_step, 40, 1e-9);
  // Every texel of the charts (32 x 64, 32 x 64, 32 x 32) against its
  // right and lower neighbours in them.
  EXPECT_EQ(steps.interior_pairs, 2 * (31 * 64 + 32 * 63) + 2 * 31 * 32);
  EXPECT_EQ(steps.interior_step, 0);
}

TEST(ColourSteps, MeasuresTheStepBetweenNeighbouringTexelsInsideAChart) {
  // One chart, no seam: a ramp of 2 grey levels a texel across, none down.
  TexturedMesh model;
  TexturePage& page = model.pages.emplace_back();
  page.image = cv::Mat3b(64, 64, cv::Vec3b(0, 0, 0));
  appendChart(page, 0, 4, 0, 4, {4, 4}, kTexels, cv::Vec3b(0, 0, 0));
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) page.image(y, x) = cv::Vec3b(2 * x, 2 * x + 10, 2 * x + 20);
  }
  const ColourSteps steps = colourSteps(model, weldModel(model));
  EXPECT_EQ(steps.seam_samples, 0);
  EXPECT_EQ(steps.seam_step, 0);
  // 31 x 32 pairs across, 2 apart; 32 x 31 down, alike.
  EXPECT_EQ(steps.interior_pairs, 2 * 31 * 32);
  EXPECT_NEAR(steps.interior_step, 1.0, 1e-12);
}

TEST(ColourSteps, MeasuresEachChannelsStepAndAveragesThem) {
  // The right chart differs in blue by 30, in green by 0, in red by 60: a
  // mean step of 30 grey levels.
  TexturedMesh model;
  TexturePage& page = model.pages.emplace_back();
  page.image = cv::Mat3b(64, 128, cv::Vec3b(0, 0, 0));  // powers of two: the uvs exact in floats
  appendChart(page, 0, 2, 0, 4, {4, 4}, kTexels, cv::Vec3b(100, 100, 100));
  appendChart(page, 2, 4, 0, 4, {40, 4}, kTexels, cv::Vec3b(130, 100, 40));
  const ColourSteps steps = colourSteps(model, weldModel(model));
  EXPECT_EQ(steps.seam_samples, 4 * kTexels);
  EXPECT_NEAR(steps.seam_step, 30, 1e-9);
}

}  // namespace
}  // namespace hullmap
