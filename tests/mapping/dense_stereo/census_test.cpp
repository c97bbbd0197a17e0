// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/census.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hullmap {
namespace {

TEST(Census, SetsABitForEveryPixelDarkerThanTheWindowMeanInRowOrder) {
  cv::Mat1b image(9, 11, static_cast<unsigned char>(100));
  image(4, 5) = 50;  // the centre of the window at (5, 4)
  image(1, 1) = 10;  // that window's top-left pixel
  const CensusImage census = censusTransform(image);
  ASSERT_EQ(census.width, 11);
  ASSERT_EQ(census.height, 9);
  // The window at (5, 4) has a mean of 6160 / 63 = 97.8: its two dark pixels
  // are below it, the top-left one the highest of 63 bits, the centre the
  // 32nd (row 3 of 7, column 4 of 9).
  EXPECT_EQ(census.row(4)[5], std::uint64_t{1} << 62 | std::uint64_t{1} << 31);
  // A uniform window has no pixel below its mean; a window holding the
  // dark centre has only that one below (its mean is 99.2).
  EXPECT_EQ(census.row(8)[0], 0u);
  EXPECT_EQ(census.row(7)[9], std::uint64_t{1} << (62 - 0 * 9 - 0));  // (5, 4) is its top-left pixel
}

TEST(Census, IgnoresAnyChangeOfBrightnessThatKeepsTheOrder) {
  cv::Mat1b image(20, 20);
  cv::randu(image, 0, 120);
  cv::Mat1b brighter = image * 2 + 10;  // a lamp's gain and the water's veil
  const CensusImage a = censusTransform(image), b = censusTransform(brighter);
  EXPECT_EQ(a.bits, b.bits);
}

// 16-bit fine grey (256ths of a level) gives the 8-bit image's bits, and
// tells apart what rounding to whole levels makes equal.
TEST(Census, ReadsFineGreyAsItsEightBitImageAndSeesItsFractions) {
  cv::Mat1b image(20, 20);
  cv::randu(image, 0, 250);
  cv::Mat1w fine;
  image.convertTo(fine, CV_16U, 256);
  EXPECT_EQ(censusTransform(image).bits, censusTransform(fine).bits);

  cv::Mat1w faint(9, 9, static_cast<std::uint16_t>(128 * 256));
  faint(4, 4) = 128 * 256 - 100;  // four tenths of a level darker: 128 in whole levels
  EXPECT_EQ(censusTransform(faint).row(4)[4], std::uint64_t{1} << 31);
  cv::Mat1b rounded;
  faint.convertTo(rounded, CV_8U, 1.0 / 256);
  EXPECT_EQ(censusTransform(rounded).row(4)[4], 0u);
}

// Samples `step` pixels apart see what a plain census sees in the image
// made of every step-th pixel: the same 63 samples, the same mean.
TEST(Census, SamplesStepPixelsApartAsThePlainCensusOfTheSubsampledImage) {
  constexpr int kStep = 3;
  cv::Mat1w image(90, 120);
  cv::randu(image, 0, 60000);
  cv::Mat1w subsampled(image.rows / kStep, image.cols / kStep);
  for (int v = 0; v < subsampled.rows; ++v) {
    for (int u = 0; u < subsampled.cols; ++u) subsampled(v, u) = image(kStep * v, kStep * u);
  }
  const CensusImage sparse = censusTransform(image, kStep), plain = censusTransform(subsampled);
  int compared = 0;
  // Away from the borders, where the two repeat different border pixels.
  for (int v = CensusImage::kHalfHeight; v < subsampled.rows - CensusImage::kHalfHeight; ++v) {
    for (int u = CensusImage::kHalfWidth; u < subsampled.cols - CensusImage::kHalfWidth; ++u) {
      ASSERT_EQ(sparse.row(kStep * v)[kStep * u], plain.row(v)[u]) << "at subsampled (" << u << ", " << v << ")";
      ++compared;
    }
  }
  EXPECT_EQ(compared, (30 - 2 * CensusImage::kHalfHeight) * (40 - 2 * CensusImage::kHalfWidth));
  EXPECT_THROW(censusTransform(image, 0), InputError);
}

}  // namespace
}  // namespace hullmap
