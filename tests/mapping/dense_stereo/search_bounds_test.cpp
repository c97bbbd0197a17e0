// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/search_bounds.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dense_stereo/census.h"

namespace hullmap {
namespace {

constexpr int kWidth = 200, kHeight = 120;

// Remap tables of a rectified image that shows its raw image everywhere
// except a black border `border` px wide down its left side.
std::pair<cv::Mat, cv::Mat> tablesWithLeftBorder(int border) {
  cv::Mat map_x(kHeight, kWidth, CV_32FC1), map_y(kHeight, kWidth, CV_32FC1);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      map_x.at<float>(y, x) = x < border ? -1.0f : static_cast<float>(x);
      map_y.at<float>(y, x) = static_cast<float>(y);
    }
  }
  return {map_x, map_y};
}

SemiGlobalOptions searchRange() {
  SemiGlobalOptions options;
  options.min_disparity = 10;
  options.disparities = 40;
  options.prefilter_sigma_px = 1.0;
  return options;
}

TEST(SearchBounds, APixelIsMatchableWhereItsCensusWindowShowsThePicture) {
  const auto [map_x, map_y] = tablesWithLeftBorder(20);
  const cv::Mat1b matchable = matchablePixels(map_x, map_y, {kWidth, kHeight}, searchRange());
  // The 9 x 7 samples, 2 px apart, widened by the blur's 3 px reach: 11 px
  // across, 9 px down.
  const int step = searchRange().census_step_px;
  const int reach_x = CensusImage::reachX(step) + 3, reach_y = CensusImage::reachY(step) + 3;
  EXPECT_EQ(matchable(60, 20 + reach_x - 1), 0);
  EXPECT_EQ(matchable(60, 20 + reach_x), 255);
  EXPECT_EQ(matchable(reach_y - 1, 100), 0);
  EXPECT_EQ(matchable(reach_y, 100), 255);
  EXPECT_EQ(matchable(kHeight - 1 - reach_y, kWidth - 1 - reach_x), 255);
  EXPECT_EQ(matchable(kHeight - reach_y, 100), 0);
}

TEST(SearchBounds, KeepsOnlyMatchesWhoseWholeSearchRunsInsideTheRightPicture) {
  const SemiGlobalOptions options = searchRange();
  const auto [left_x, left_y] = tablesWithLeftBorder(0);
  const auto [right_x, right_y] = tablesWithLeftBorder(20);
  const cv::Mat1b left = matchablePixels(left_x, left_y, {kWidth, kHeight}, options);
  const cv::Mat1b right = matchablePixels(right_x, right_y, {kWidth, kHeight}, options);
  DisparityMap matches{cv::Mat1f(kHeight, kWidth, 25.0f), cv::Mat1f(kHeight, kWidth, 1.0f)};
  keepMatchesSearchedInsideThePictures(matches, left, right, nullptr, options);
  // The nearest end of the search, disparity 10 + 39, must land on a
  // matchable right pixel: column x - 49 at least 20 + 11.
  const int reach_x = CensusImage::reachX(options.census_step_px) + 3;
  const int reach_y = CensusImage::reachY(options.census_step_px) + 3;
  const int first_kept = 20 + reach_x + options.min_disparity + options.disparities - 1;
  EXPECT_TRUE(std::isnan(matches.disparity(60, first_kept - 1)));
  EXPECT_EQ(matches.confidence(60, first_kept - 1), 0);
  EXPECT_EQ(matches.disparity(60, first_kept), 25.0f);
  EXPECT_EQ(matches.disparity(60, kWidth - 1 - reach_x), 25.0f);
  EXPECT_TRUE(std::isnan(matches.disparity(60, kWidth - 1)));  // its own window leaves the left picture

  // Along a curve that bends the far end 10 rows down, the rows near the
  // bottom lose their matches too.
  BendTable bends;
  bends.cell_px = 16;
  bends.columns = (kWidth - 2) / 16 + 2;
  bends.rows = (kHeight - 2) / 16 + 2;
  bends.first = options.min_disparity;
  bends.disparities = options.disparities;
  bends.values.assign(static_cast<size_t>(bends.columns) * bends.rows * bends.disparities, 0.0f);
  for (size_t node = 0; node < static_cast<size_t>(bends.columns) * bends.rows; ++node) {
    bends.values[node * bends.disparities] = 10.0f;  // disparity index 0: the far end
  }
  DisparityMap bent{cv::Mat1f(kHeight, kWidth, 25.0f), cv::Mat1f(kHeight, kWidth, 1.0f)};
  keepMatchesSearchedInsideThePictures(bent, left, right, &bends, options);
  EXPECT_EQ(bent.disparity(60, first_kept), 25.0f);
  EXPECT_TRUE(std::isnan(bent.disparity(kHeight - 1 - reach_y, first_kept)));
  EXPECT_EQ(bent.disparity(kHeight - 1 - reach_y - 10, first_kept), 25.0f);
}

}  // namespace
}  // namespace hullmap
