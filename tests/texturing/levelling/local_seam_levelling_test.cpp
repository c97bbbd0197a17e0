// SPDX-License-Identifier: GPL-3.0-or-later
// Local seam levelling on charts laid out by hand (support/charted_plate.h):
// a plate split into two charts whose colours step at their seam.
#include "levelling/local_seam_levelling.h"

#include <gtest/gtest.h>

#include "atlas/welded_model.h"
#include "evaluation/colour_steps.h"
#include "support/charted_plate.h"

namespace hullmap {
namespace {

using testing_support::splitPlateAndALoneChart;

const cv::Vec3b kLeft(100, 100, 100), kRight(140, 140, 140), kAlone(60, 60, 60);

TEST(LocalSeamLevelling, SpreadsASeamsStepOverAStripAndLeavesTheRestAsItWas) {
  TexturedMesh model = splitPlateAndALoneChart(kLeft, kRight, kAlone);
  const TexturedMesh original = model;
  const WeldedModel welded = weldModel(model);
  ASSERT_NEAR(colourSteps(model, welded).seam_step, 40, 1e-9);

  LocalSeamLevellingOptions options;
  options.strip_px = 10;
  const LocalSeamLevellingSummary summary = levelSeamsLocally(model, options);
  const ColourSteps after = colourSteps(model, welded);
  std::printf("seam step %.2f, interior step %.2f; %ld seam texels, %ld strip texels, mean change %.2f\n",
              after.seam_step, after.interior_step, summary.seam_texels, summary.strip_texels, summary.mean_change);
  EXPECT_LT(after.seam_step, 3.0);
  // A ramp of 20 levels over 10 texels each side: about 2 a texel next to
  // the seam, 0 elsewhere.
  EXPECT_LT(after.interior_step, 1.0);
  EXPECT_EQ(summary.seam_texels, 2 * 64) << "each side's column along the seam, 64 texels high";
  EXPECT_EQ(summary.strip_texels, 2 * 9 * 64) << "9 more columns each side";

  const cv::Mat3b& image = model.pages[0].image;
  const cv::Mat3b& was = original.pages[0].image;
  for (const int y : {10, 36, 60}) {
    // The left chart's texels x 4 to 35 (the seam's column 35), the right's 44 to 75 (44).
    EXPECT_NEAR(image(y, 35)[1], 120, 1) << "at the seam";
    EXPECT_NEAR(image(y, 44)[1], 120, 1);
    EXPECT_NEAR(image(y, 30)[1], 110, 2) << "half way across the strip";
    EXPECT_NEAR(image(y, 49)[1], 130, 2);
    for (const int x : {5, 20, 25, 54, 60, 74}) EXPECT_EQ(image(y, x), was(y, x)) << "beyond the strip, x " << x;
    // The padding beside the seam follows its chart's edge.
    EXPECT_NEAR(image(y, 36)[1], 120, 1);
    EXPECT_NEAR(image(y, 43)[1], 120, 1);
  }
  for (int y = 0; y < 128; ++y) {
    for (int x = 84; x < 128; ++x) EXPECT_EQ(image(y, x), was(y, x)) << "the lone chart at " << x << ", " << y;
  }
}

TEST(LocalSeamLevelling, KeepsTheTexturesOwnGradientsInTheStrip) {
  TexturedMesh model = splitPlateAndALoneChart(kLeft, kRight, kAlone);
  // A vertical ramp of 1 grey level a row over both halves: the seam's
  // step is across x, the texture's detail along y.
  cv::Mat3b& image = model.pages[0].image;
  for (int y = 0; y < 80; ++y) {
    for (int x = 0; x < 84; ++x) {
      if (image(y, x)[0] > 0) image(y, x) += cv::Vec3b::all(static_cast<uchar>(y));
    }
  }
  levelSeamsLocally(model);
  for (const int x : {30, 35, 44, 49}) {
    for (int y = 10; y < 60; ++y) {
      EXPECT_NEAR(image(y + 1, x)[2] - image(y, x)[2], 1, 1) << "the ramp along the seam at x " << x << ", y " << y;
    }
  }
  EXPECT_NEAR(image(36, 35)[2], image(36, 44)[2], 2) << "the two sides meet";
}

}  // namespace
}  // namespace hullmap
