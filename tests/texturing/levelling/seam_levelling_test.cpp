// SPDX-License-Identifier: GPL-3.0-or-later
// Charts laid out by hand (support/charted_plate.h): a plate of 8 x 8
// squares split down its middle into two charts of uniform colours 40
// grey levels apart, and a chart elsewhere that touches neither.
#include "levelling/seam_levelling.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "atlas/welded_model.h"
#include "evaluation/colour_steps.h"
#include "support/charted_plate.h"

namespace hullmap {
namespace {

using testing_support::appendChart;

constexpr int kTexels = 8;  // a 5 cm square's texels
const cv::Vec3b kLeft(100, 100, 100), kRight(140, 140, 140), kAlone(60, 60, 60);

// The split plate and the lone chart on one page (support/charted_plate.h).
TexturedMesh onePage() { return testing_support::splitPlateAndALoneChart(kLeft, kRight, kAlone, kTexels); }

// The same with the right half on a page of its own.
TexturedMesh twoPages() {
  TexturedMesh model;
  TexturePage& left = model.pages.emplace_back();
  left.image = cv::Mat3b(128, 128, cv::Vec3b(0, 0, 0));
  appendChart(left, 0, 4, 0, 8, {4, 4}, kTexels, kLeft);
  appendChart(left, 0, 4, 0, 4, {88, 4}, kTexels, kAlone, 10.0f);
  TexturePage& right = model.pages.emplace_back();
  right.image = cv::Mat3b(128, 64, cv::Vec3b(0, 0, 0));
  appendChart(right, 4, 8, 0, 8, {12, 16}, kTexels, kRight);
  return model;
}

TEST(SeamLevelling, BringsTwoChartsOfDifferentBrightnessToOneColourAtTheirSeam) {
  TexturedMesh model = onePage();
  const WeldedModel welded = weldModel(model);
  const ColourSteps before = colourSteps(model, welded);
  EXPECT_NEAR(before.seam_step, 40, 1e-9);
  EXPECT_EQ(before.interior_step, 0);

  const SeamLevellingSummary summary = levelSeams(model);
  EXPECT_EQ(summary.unknowns, 45u + 45u + 25u) << "each chart's vertices";
  EXPECT_EQ(summary.seam_vertices, 2u * 9u) << "the seam's 9 vertices in each half";
  EXPECT_GT(summary.iterations, 0);

  const ColourSteps after = colourSteps(model, welded);
  std::printf("seam step %.2f -> %.2f, interior step %.3f, mean offset %.2f, %d iterations\n", before.seam_step,
              after.seam_step, after.interior_step, summary.mean_offset, summary.iterations);
  EXPECT_LT(after.seam_step, 1.0);
  EXPECT_EQ(after.seam_samples, before.seam_samples);
  // The charts change smoothly towards the seam, not in a step of their own.
  EXPECT_LT(after.interior_step, 1.0);
  // Both sides meet half way, each moved by about half the step.
  const cv::Mat3b& image = model.pages[0].image;
  for (const int y : {6, 36, 66}) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(image(y, 35)[c], 120, 2) << "left of the seam, row " << y;
      EXPECT_NEAR(image(y, 44)[c], 120, 2) << "right of the seam, row " << y;
    }
  }
}

TEST(SeamLevelling, LeavesAChartThatTouchesNoSeamAndTheTexelsBesideChartsAsTheyWere) {
  const TexturedMesh original = onePage();
  TexturedMesh model = original;
  model.pages[0].image = original.pages[0].image.clone();
  levelSeams(model);
  const cv::Mat3b &before = original.pages[0].image, &after = model.pages[0].image;
  // The lone chart's texels and its padding (the 3 texels painted round it).
  const cv::Rect alone(85, 1, 38, 38);
  EXPECT_EQ(cv::norm(after(alone), before(alone), cv::NORM_INF), 0);
  // Texels beyond every chart's padding: the column between the halves,
  // the rows below them.
  EXPECT_EQ(cv::norm(after.col(40), before.col(40), cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(after.rowRange(72, 128), before.rowRange(72, 128), cv::NORM_INF), 0);
  // While the halves did change.
  EXPECT_GT(cv::norm(after(cv::Rect(4, 4, 72, 64)), before(cv::Rect(4, 4, 72, 64)), cv::NORM_INF), 10);
}

TEST(SeamLevelling, LevelsASeamBetweenChartsOnDifferentPages) {
  TexturedMesh model = twoPages();
  const WeldedModel welded = weldModel(model);
  const ColourSteps before = colourSteps(model, welded);
  EXPECT_NEAR(before.seam_step, 40, 1e-9);
  const cv::Mat3b alone_before = model.pages[0].image(cv::Rect(85, 1, 38, 38)).clone();

  const SeamLevellingSummary summary = levelSeams(model);
  EXPECT_EQ(summary.unknowns, 45u + 25u + 45u);
  EXPECT_EQ(summary.seam_vertices, 18u);
  const ColourSteps after = colourSteps(model, welded);
  std::printf("across pages: seam step %.2f -> %.2f\n", before.seam_step, after.seam_step);
  EXPECT_LT(after.seam_step, 1.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(model.pages[0].image(36, 35)[c], 120, 2) << "left page, beside the seam";
    EXPECT_NEAR(model.pages[1].image(48, 12)[c], 120, 2) << "right page, beside the seam";
  }
  EXPECT_EQ(cv::norm(model.pages[0].image(cv::Rect(85, 1, 38, 38)), alone_before, cv::NORM_INF), 0);
}

TEST(SeamLevelling, LeavesAModelWithoutSeamsAsItWas) {
  TexturedMesh model;
  TexturePage& page = model.pages.emplace_back();
  page.image = cv::Mat3b(64, 64, cv::Vec3b(0, 0, 0));
  appendChart(page, 0, 4, 0, 4, {4, 4}, kTexels, cv::Vec3b(0, 0, 0));
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) page.image(y, x) = cv::Vec3b(3 * x, 2 * y, 200 - x - y);
  }
  const cv::Mat3b before = page.image.clone();
  const SeamLevellingSummary summary = levelSeams(model);
  EXPECT_EQ(summary.unknowns, 25u);
  EXPECT_EQ(summary.seam_vertices, 0u);
  EXPECT_EQ(summary.mean_offset, 0);
  EXPECT_EQ(cv::norm(model.pages[0].image, before, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace hullmap
