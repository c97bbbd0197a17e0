// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/subpixel_refinement.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include "support/sinusoid_texture.h"

namespace hullmap {
namespace {

using testing_support::SinusoidTexture;

constexpr int kWidth = 320, kHeight = 200;

// The true disparity at each left pixel, and a pair in which the right
// image shows the left's surface point (x, y) at x - disparity(x, y), with
// the right camera's gain and offset and 8-bit rounding.
struct Pair {
  cv::Mat1b left, right;
  std::function<double(double, double)> disparity;
};
Pair pairOf(const SinusoidTexture& texture, double constant, double slope_x, double gain = 1, double offset = 0) {
  Pair pair;
  // d(x) = constant + slope_x (x - 160): the right pixel xr = x - d(x) sees
  // the left's x = (xr + constant - 160 slope_x) / (1 - slope_x).
  pair.disparity = [=](double x, double) { return constant + slope_x * (x - 160); };
  pair.left.create(kHeight, kWidth);
  pair.right.create(kHeight, kWidth);
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      pair.left(y, x) = cv::saturate_cast<unsigned char>(texture(x, y));
      const double seen = (x + constant - 160 * slope_x) / (1 - slope_x);
      pair.right(y, x) = cv::saturate_cast<unsigned char>(gain * texture(seen, y) + offset);
    }
  }
  return pair;
}

// The matcher's output as refinement meets it: the truth off by up to
// `error` px at random, everywhere the right image holds the match.
DisparityMap startingMatches(const Pair& pair, double error, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> off(-error, error);
  DisparityMap map{cv::Mat1f(kHeight, kWidth, NAN), cv::Mat1f(kHeight, kWidth, 1.0f)};
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 48; x < kWidth; ++x) map.disparity(y, x) = static_cast<float>(pair.disparity(x, y) + off(random));
  }
  return map;
}

// The median absolute disparity error over the image's inner part.
double medianError(const DisparityMap& map, const Pair& pair) {
  std::vector<double> errors;
  for (int y = 20; y < kHeight - 20; ++y) {
    for (int x = 60; x < kWidth - 20; ++x) {
      if (std::isfinite(map.disparity(y, x))) errors.push_back(std::abs(map.disparity(y, x) - pair.disparity(x, y)));
    }
  }
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  return errors[errors.size() / 2];
}

// Whether two disparity maps are the same, NaN for NaN.
bool sameDisparities(const cv::Mat1f& a, const cv::Mat1f& b) {
  for (int y = 0; y < a.rows; ++y) {
    for (int x = 0; x < a.cols; ++x) {
      const bool both_nan = std::isnan(a(y, x)) && std::isnan(b(y, x));
      if (!both_nan && a(y, x) != b(y, x)) return false;
    }
  }
  return true;
}

TEST(SubpixelRefinement, AlignsAFaintTextureToAFewHundredthsOfAPixel) {
  // Four grey levels of contrast, as on a hull's paint; the matcher's
  // V fit leaves errors of a few tenths of a pixel.
  const SinusoidTexture texture(3, 4.0);
  const Pair pair = pairOf(texture, 20.3, 0.0);
  DisparityMap matches = startingMatches(pair, 0.4, 1);
  const double before = medianError(matches, pair);
  refineDisparities(pair.left, pair.right, nullptr, {}, matches);
  const double after = medianError(matches, pair);
  EXPECT_GT(before, 0.15);
  EXPECT_LT(after, 0.05);
}

TEST(SubpixelRefinement, FollowsASlantedSurfaceAndAGainBetweenTheCameras) {
  // The disparity changes by 0.08 px per pixel (a plate seen obliquely),
  // and the right camera is 20 % brighter with an offset.
  const SinusoidTexture texture(5, 30.0);
  const Pair pair = pairOf(texture, 30.0, 0.08, 1.2, -10);
  DisparityMap matches = startingMatches(pair, 0.4, 2);
  refineDisparities(pair.left, pair.right, nullptr, {}, matches);
  EXPECT_LT(medianError(matches, pair), 0.03);
}

// Below a slope of 1/8 px per pixel a window row's partners are read with
// plain loads, above it with gathers: both follow their slant.
TEST(SubpixelRefinement, FollowsASteepSlantAsWellAsAShallowOne) {
  const SinusoidTexture texture(5, 30.0);
  for (const double slope : {0.1, 0.2}) {
    const Pair pair = pairOf(texture, 30.0 + 160 * slope, slope);
    DisparityMap matches = startingMatches(pair, 0.4, 7);
    refineDisparities(pair.left, pair.right, nullptr, {}, matches);
    EXPECT_LT(medianError(matches, pair), 0.03) << "slope " << slope;
  }
}

// Started 3 px from the truth, the alignment slides towards it (or to a
// nearer minimum of the texture): every value that would move more than
// max_shift_px keeps the matcher's, and none moves further.
TEST(SubpixelRefinement, KeepsTheMatchersValueWhereTheAlignmentSlidesAway) {
  const Pair pair = pairOf(SinusoidTexture(9, 30.0), 20.0, 0.0);
  DisparityMap matches = startingMatches(pair, 0.0, 3);
  matches.disparity += 3.0f;
  const cv::Mat1f before = matches.disparity.clone();
  refineDisparities(pair.left, pair.right, nullptr, {}, matches);
  int kept = 0, valid = 0, too_far = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (!std::isfinite(before(y, x))) continue;
      ++valid;
      too_far += std::abs(matches.disparity(y, x) - before(y, x)) > 1.0f;
      kept += matches.disparity(y, x) == before(y, x);
    }
  }
  std::printf("kept %d of %d\n", kept, valid);
  EXPECT_EQ(too_far, 0);
  EXPECT_GT(kept, valid / 2);
}

// The plane fits' box sums are moved down strips of rows of a fixed
// height, whatever the threads: one thread gives the same bytes as several.
TEST(SubpixelRefinement, GivesTheSameDisparitiesOnOneThreadAsOnSeveral) {
  const Pair pair = pairOf(SinusoidTexture(5, 30.0), 30.0, 0.08, 1.2, -10);
  DisparityMap several = startingMatches(pair, 0.4, 6);
  DisparityMap one = several;
  one.disparity = several.disparity.clone();
  refineDisparities(pair.left, pair.right, nullptr, {}, several);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  refineDisparities(pair.left, pair.right, nullptr, {}, one);
  omp_set_num_threads(threads);
  EXPECT_TRUE(sameDisparities(several.disparity, one.disparity));
}

TEST(SubpixelRefinement, TurnedOffChangesNothing) {
  const Pair pair = pairOf(SinusoidTexture(3, 20.0), 20.3, 0.0);
  DisparityMap matches = startingMatches(pair, 0.4, 4);
  const cv::Mat1f before = matches.disparity.clone();
  SubpixelRefinementOptions off;
  off.enabled = false;
  refineDisparities(pair.left, pair.right, nullptr, off, matches);
  EXPECT_TRUE(sameDisparities(matches.disparity, before));
}

TEST(SubpixelRefinement, RefusesImagesOfAnotherSize) {
  const Pair pair = pairOf(SinusoidTexture(3, 20.0), 20.3, 0.0);
  DisparityMap matches = startingMatches(pair, 0.4, 5);
  cv::Mat1b small(10, 10, static_cast<unsigned char>(0));
  EXPECT_THROW(refineDisparities(small, small, nullptr, {}, matches), std::exception);
}

}  // namespace
}  // namespace hullmap
