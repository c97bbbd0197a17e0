// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/image_encoding.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace hullmap {
namespace {

// A 4 x 4 image whose red, green and blue are 0.25, 0.5 and 1.0 everywhere.
cv::Mat3f flatColour() { return cv::Mat3f(4, 4, cv::Vec3f(0.25f, 0.5f, 1.0f)); }

long displayed(double linear, double full_scale) { return std::lround(full_scale * std::pow(linear, 1 / 2.2)); }

TEST(ImageEncoding, StoresRgbAsBgrWithADisplayGamma) {
  const cv::Mat rgb8 = encodeImage(flatColour(), ImageEncoding::kRgb, 8);
  ASSERT_EQ(rgb8.type(), CV_8UC3);
  EXPECT_EQ(rgb8.at<cv::Vec3b>(1, 2)[2], displayed(0.25, 255));  // red last
  EXPECT_EQ(rgb8.at<cv::Vec3b>(1, 2)[0], 255);
  const cv::Mat rgb16 = encodeImage(flatColour(), ImageEncoding::kRgb, 16);
  ASSERT_EQ(rgb16.type(), CV_16UC3);
  EXPECT_EQ(rgb16.at<cv::Vec3w>(0, 0)[1], displayed(0.5, 65535));
}

TEST(ImageEncoding, KeepsTheChannelEachBayerFilterPasses) {
  const double r = displayed(0.25, 65535), g = displayed(0.5, 65535), b = 65535;
  struct Case {
    ImageEncoding encoding;
    double top_left, top_right, bottom_left, bottom_right;
  };
  for (const Case& c : {Case{ImageEncoding::kBayerRggb, r, g, g, b}, Case{ImageEncoding::kBayerBggr, b, g, g, r},
                        Case{ImageEncoding::kBayerGrbg, g, r, b, g}, Case{ImageEncoding::kBayerGbrg, g, b, r, g}}) {
    const cv::Mat raw = encodeImage(flatColour(), c.encoding, 16);
    ASSERT_EQ(raw.type(), CV_16UC1);
    // The 2 x 2 pattern repeats: check the second repetition.
    EXPECT_EQ(raw.at<std::uint16_t>(2, 2), c.top_left) << imageEncodingName(c.encoding);
    EXPECT_EQ(raw.at<std::uint16_t>(2, 3), c.top_right) << imageEncodingName(c.encoding);
    EXPECT_EQ(raw.at<std::uint16_t>(3, 2), c.bottom_left) << imageEncodingName(c.encoding);
    EXPECT_EQ(raw.at<std::uint16_t>(3, 3), c.bottom_right) << imageEncodingName(c.encoding);
  }
}

TEST(ImageEncoding, ClampsAndRefusesOtherBitDepths) {
  const cv::Mat3f hot(2, 2, cv::Vec3f(1.7f, -0.2f, 0.5f));
  const cv::Mat mono = encodeImage(hot, ImageEncoding::kMono, 8);
  ASSERT_EQ(mono.type(), CV_8UC1);
  EXPECT_EQ(mono.at<std::uint8_t>(0, 0), displayed(0.2126 + 0.0722 * 0.5, 255));
  EXPECT_EQ(encodeImage(hot, ImageEncoding::kRgb, 8).at<cv::Vec3b>(0, 0)[2], 255);
  EXPECT_THROW(encodeImage(hot, ImageEncoding::kRgb, 12), InputError);
}

}  // namespace
}  // namespace hullmap
