// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/semi_global_matching.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "support/sinusoid_texture.h"

namespace hullmap {
namespace {

// A pair whose right image shows the left's texture `disparity` px to the
// left and `vertical` px lower: right(x, y) = left(x + disparity, y - vertical).
std::pair<cv::Mat1b, cv::Mat1b> shiftedPair(double disparity, double vertical) {
  const testing_support::SinusoidTexture texture(7, 45.0);
  cv::Mat1b left(240, 320), right(240, 320);
  for (int y = 0; y < left.rows; ++y) {
    for (int x = 0; x < left.cols; ++x) {
      left(y, x) = cv::saturate_cast<unsigned char>(texture(x, y));
      right(y, x) = cv::saturate_cast<unsigned char>(texture(x + disparity, y - vertical));
    }
  }
  return {left, right};
}

struct Accuracy {
  double completeness, median_error, within_half_px;
};
Accuracy accuracyOf(const DisparityMap& map, double truth, int margin) {
  std::vector<double> errors;
  int pixels = 0;
  for (int y = margin; y < map.disparity.rows - margin; ++y) {
    for (int x = margin + 64; x < map.disparity.cols - margin; ++x) {  // where the right image holds the match
      ++pixels;
      if (std::isfinite(map.disparity(y, x))) errors.push_back(std::abs(map.disparity(y, x) - truth));
    }
  }
  std::sort(errors.begin(), errors.end());
  const double within = std::count_if(errors.begin(), errors.end(), [](double e) { return e < 0.5; });
  return {static_cast<double>(errors.size()) / pixels, errors.empty() ? INFINITY : errors[errors.size() / 2],
          errors.empty() ? 0 : within / errors.size()};
}

SemiGlobalOptions smallRange() {
  SemiGlobalOptions options;
  options.min_disparity = 8;
  options.disparities = 48;
  return options;
}

// The sub-disparity fit leans towards whole disparities ("pixel
// locking", a known trait of SGM, stronger with stronger smoothness):
// 0.25 px at a fraction of 0.3 here with the default P1 = 40 (0.20 px
// with P1 = 14, 0.15 px with P1 = 7), under 0.25 % of the depth at 0.6 m
// behind the default rig; the refinement on the grey values takes it out
// (subpixel_refinement.h).
TEST(SemiGlobalMatching, FindsAConstantSubpixelDisparityOnRows) {
  const auto [left, right] = shiftedPair(23.3, 0);
  const DisparityMap map = matchSemiGlobal(left, right, nullptr, smallRange());
  const Accuracy accuracy = accuracyOf(map, 23.3, 8);
  EXPECT_GT(accuracy.completeness, 0.95);
  EXPECT_LT(accuracy.median_error, 0.27);
  EXPECT_GT(accuracy.within_half_px, 0.98);
  // Confidence where valid, none where not.
  EXPECT_GT(map.confidence(120, 200), 0);
}

// The match lies 0.7 px below the row: along the curve the bend table
// describes, the matcher finds it as well as on rows; on rows it does worse.
TEST(SemiGlobalMatching, FollowsTheEpipolarCurvesOffTheRows) {
  const auto [left, right] = shiftedPair(23.3, 0.7);
  const SemiGlobalOptions options = smallRange();
  BendTable bends;
  bends.cell_px = 16;
  bends.columns = 320 / 16 + 2;
  bends.rows = 240 / 16 + 2;
  bends.first = options.min_disparity;
  bends.disparities = options.disparities;
  bends.values.assign(static_cast<size_t>(bends.columns) * bends.rows * bends.disparities, 0.7f);
  const Accuracy along = accuracyOf(matchSemiGlobal(left, right, &bends, options), 23.3, 8);
  const Accuracy rows = accuracyOf(matchSemiGlobal(left, right, nullptr, options), 23.3, 8);
  EXPECT_GT(along.completeness, 0.95);
  EXPECT_LT(along.median_error, 0.27);
  EXPECT_GT(along.within_half_px, 0.98);
  EXPECT_GT(along.completeness * along.within_half_px, rows.completeness * rows.within_half_px);
}

bool sameBytes(const DisparityMap& a, const DisparityMap& b) {
  // NaN compares unequal to itself: compare the bytes.
  return a.disparity.size() == b.disparity.size() &&
         std::memcmp(a.disparity.data, b.disparity.data, a.disparity.total() * sizeof(float)) == 0 &&
         std::memcmp(a.confidence.data, b.confidence.data, a.confidence.total() * sizeof(float)) == 0;
}

// On one thread (inside another parallel region) the two sweeps run one
// after the other instead of meeting in the middle; a reused workspace
// holds the last pair's sums; without a workspace the sweeps keep a block
// of rows' sums at a time and work the other's paths out again. None of
// these changes a single disparity, and the images given stay as they
// were. 241 rows: halves of 120 and 121 rows, neither a whole number of
// the blocks of 32.
TEST(SemiGlobalMatching, GivesTheSameDisparitiesWithOrWithoutAWorkspaceOnOneThreadOrTwo) {
  const auto [full_left, full_right] = shiftedPair(23.3, 0);
  const auto [other_left, other_right] = shiftedPair(17.6, 0);
  cv::Mat1b left, right;
  cv::vconcat(full_left, full_left.rowRange(0, 1), left);
  cv::vconcat(full_right, full_right.rowRange(0, 1), right);
  const cv::Mat1b left_before = left.clone();
  const DisparityMap two_threads = matchSemiGlobal(left, right, nullptr, smallRange());
  EXPECT_EQ(cv::norm(left, left_before, cv::NORM_INF), 0.0);  // the input left as it was
  MatchingWorkspace workspace;
  matchSemiGlobal(other_left, other_right, nullptr, smallRange(), &workspace);
  EXPECT_EQ(workspace.bytes(), static_cast<size_t>(320 * 240 * 48 * 3));  // a 16-bit sum and a cost per pixel and disparity
  const DisparityMap two_threads_in_workspace = matchSemiGlobal(left, right, nullptr, smallRange(), &workspace);
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(0);  // every parallel region on one thread
  const DisparityMap one_thread_in_workspace = matchSemiGlobal(left, right, nullptr, smallRange(), &workspace);
  const DisparityMap one_thread = matchSemiGlobal(left, right, nullptr, smallRange());
  omp_set_max_active_levels(levels);
  EXPECT_TRUE(sameBytes(two_threads_in_workspace, two_threads));
  EXPECT_TRUE(sameBytes(one_thread_in_workspace, two_threads));
  EXPECT_TRUE(sameBytes(one_thread, two_threads));
  EXPECT_GT(cv::countNonZero(two_threads.confidence > 0), 241 * 200);  // it matched: the comparisons compare something
}

TEST(SemiGlobalMatching, LeavesATexturelessImageUnmatched) {
  cv::Mat1b flat(120, 160, static_cast<unsigned char>(90));
  const DisparityMap map = matchSemiGlobal(flat, flat, nullptr, smallRange());
  EXPECT_EQ(cv::countNonZero(map.disparity == map.disparity), 0);  // NaN everywhere
}

// Paint of less than a grey level of texture under the sensor's noise
// (a fresh coat's is 1.3 to 1.7 % of its brightness, 0.7 of a level at a
// brightness of 50): in
// 16-bit fine grey the matcher finds more of it, and more of it right,
// than in the same images rounded to whole levels.
TEST(SemiGlobalMatching, MatchesFaintPaintBetterInFineGreyThanInWholeLevels) {
  const testing_support::SinusoidTexture texture(11, 0.7);
  std::mt19937 random(5);
  std::normal_distribution<double> noise(0, 0.5);
  cv::Mat1w left(240, 320), right(240, 320);
  for (int y = 0; y < left.rows; ++y) {
    for (int x = 0; x < left.cols; ++x) {
      left(y, x) = cv::saturate_cast<std::uint16_t>(kFineGreyLevels * (texture(x, y) + noise(random)));
      right(y, x) = cv::saturate_cast<std::uint16_t>(kFineGreyLevels * (texture(x + 23.3, y) + noise(random)));
    }
  }
  cv::Mat1b left_rounded, right_rounded;
  left.convertTo(left_rounded, CV_8U, 1.0 / kFineGreyLevels);
  right.convertTo(right_rounded, CV_8U, 1.0 / kFineGreyLevels);
  const Accuracy fine = accuracyOf(matchSemiGlobal(left, right, nullptr, smallRange()), 23.3, 8);
  const Accuracy rounded = accuracyOf(matchSemiGlobal(left_rounded, right_rounded, nullptr, smallRange()), 23.3, 8);
  // Here: all pixels matched, 99.9 % within half a disparity, against
  // 96 % and 94 %.
  EXPECT_GT(fine.completeness * fine.within_half_px, 0.98);
  EXPECT_GT(fine.completeness * fine.within_half_px, rounded.completeness * rounded.within_half_px + 0.05);
}

}  // namespace
}  // namespace hullmap
