// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/patch_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hullmap {
namespace {

// A smooth random texture (sinusoids of random direction, wavelength and
// phase), sampled with its origin at `offset`: the same texture moved
// exactly (OpenCV's warps move by multiples of 1/32 px).
cv::Mat1f texture(unsigned seed, const Eigen::Vector2d& offset = Eigen::Vector2d::Zero()) {
  cv::RNG random(seed);
  struct Wave {
    double kx, ky, phase;
  };
  std::vector<Wave> waves;
  for (int w = 0; w < 24; ++w) {
    const double angle = random.uniform(0.0, 2 * M_PI), wavelength = random.uniform(4.0, 16.0);
    waves.push_back({2 * M_PI / wavelength * std::cos(angle), 2 * M_PI / wavelength * std::sin(angle),
                     random.uniform(0.0, 2 * M_PI)});
  }
  cv::Mat1f image(200, 200);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      double value = 0;
      for (const Wave& wave : waves) value += std::sin(wave.kx * (x - offset.x()) + wave.ky * (y - offset.y()) + wave.phase);
      image(y, x) = static_cast<float>(128 + 12 * value);
    }
  }
  return image;
}

TEST(PatchAlignment, FindsAWindowMovedByAFractionOfAPixelUnderOtherLight) {
  const cv::Mat1f from = texture(7);
  const Eigen::Vector2d shift(2.3, -1.7);
  const cv::Mat1f to = 1.2 * texture(7, shift) + 15;
  for (const Eigen::Vector2d& at : {Eigen::Vector2d(60, 70), Eigen::Vector2d(120.4, 90.6), Eigen::Vector2d(140, 150)}) {
    const std::optional<Eigen::Vector2d> found = alignPatch(from, at, to, at + Eigen::Vector2d(2, -2));
    ASSERT_TRUE(found);
    EXPECT_LT((*found - (at + shift)).norm(), 0.03);
  }
}

TEST(PatchAlignment, RefusesWhatItCannotFind) {
  const cv::Mat1f from = texture(7);
  const Eigen::Vector2d at(100, 100);
  // Started too far from the partner: the nearest minimum is another.
  PatchAlignmentOptions options;
  options.max_shift_px = 3;
  EXPECT_FALSE(alignPatch(from, at, from, at + Eigen::Vector2d(8, 0), options));
  // A flat image, and a window over the border.
  EXPECT_FALSE(alignPatch(from, at, cv::Mat1f(200, 200, 90.0f), at));
  EXPECT_FALSE(alignPatch(from, Eigen::Vector2d(2, 100), from, Eigen::Vector2d(2, 100)));
  // Another texture altogether: nothing correlates.
  EXPECT_FALSE(alignPatch(from, at, texture(99), at));
}

}  // namespace
}  // namespace hullmap
