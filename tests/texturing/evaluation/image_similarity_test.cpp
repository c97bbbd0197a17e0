// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/image_similarity.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hullmap {
namespace {

// A textured image (no saturated values, so an offset of up to 40 stays exact).
cv::Mat3b texturedImage(int rows, int cols) {
  cv::Mat3b image(rows, cols);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      for (int c = 0; c < 3; ++c) {
        image(y, x)[c] = static_cast<uchar>(128 + 60 * std::sin(0.7 * x + c) * std::cos(0.45 * y - c) + ((x * 7 + y * 13) % 11) - 5);
      }
    }
  }
  return image;
}

cv::Mat1b everywhere(const cv::Mat3b& image) { return cv::Mat1b(image.size(), uchar{255}); }

TEST(ImageSimilarity, GivesNothingBeforeAnyPixel) {
  const ImageSimilarity similarity;
  EXPECT_EQ(similarity.pixels(), 0);
  EXPECT_TRUE(std::isnan(similarity.psnrDb()));
  EXPECT_TRUE(std::isnan(similarity.ssim()));
}

TEST(ImageSimilarity, FindsIdenticalImagesAlikeToTheBit) {
  const cv::Mat3b image = texturedImage(48, 64);
  ImageSimilarity similarity;
  similarity.add(image, image, everywhere(image));
  EXPECT_EQ(similarity.pixels(), 48 * 64);
  EXPECT_NEAR(similarity.ssim(), 1.0, 1e-9);
  EXPECT_TRUE(std::isinf(similarity.psnrDb()) && similarity.psnrDb() > 0) << similarity.psnrDb();
}

TEST(ImageSimilarity, GivesThePsnrOfAKnownUniformError) {
  const cv::Mat3b reference = texturedImage(48, 64);
  for (const int d : {1, 7, 40}) {
    const cv::Mat3b rendered = reference + cv::Scalar(d, d, d);
    ImageSimilarity similarity;
    similarity.add(rendered, reference, everywhere(reference));
    EXPECT_NEAR(similarity.psnrDb(), 10 * std::log10(255.0 * 255.0 / (d * d)), 1e-9) << "offset " << d;
    EXPECT_LT(similarity.ssim(), 1.0);
  }
}

TEST(ImageSimilarity, GivesTheSsimOfTwoUniformImagesFromItsLuminanceTermAlone) {
  // Uniform a and b: no variance, so SSIM = (2ab + C1) / (a^2 + b^2 + C1).
  const double a = 100, b = 130, c1 = (0.01 * 255) * (0.01 * 255);
  const cv::Mat3b rendered(40, 40, cv::Vec3b(100, 100, 100)), reference(40, 40, cv::Vec3b(130, 130, 130));
  ImageSimilarity similarity;
  similarity.add(rendered, reference, everywhere(reference));
  EXPECT_NEAR(similarity.ssim(), (2 * a * b + c1) / (a * a + b * b + c1), 1e-9);
}

TEST(ImageSimilarity, PoolsEveryPixelOfEveryImageAlike) {
  // 1000 pixels off by 3 and 3000 off by 9: mean squared error (9 + 3 x 81) / 4.
  const cv::Mat3b small = texturedImage(20, 50), large = texturedImage(60, 50);
  ImageSimilarity similarity;
  similarity.add(small + cv::Scalar(3, 3, 3), small, everywhere(small));
  similarity.add(large - cv::Scalar(9, 9, 9), large, everywhere(large));
  EXPECT_EQ(similarity.pixels(), 4000);
  EXPECT_NEAR(similarity.psnrDb(), 10 * std::log10(255.0 * 255.0 / ((9.0 + 3 * 81.0) / 4)), 1e-9);
}

TEST(ImageSimilarity, ComparesOnlyThePixelsOfTheMask) {
  const cv::Mat3b reference = texturedImage(60, 80);
  cv::Mat1b mask(reference.size(), uchar{0});
  mask(cv::Rect(10, 5, 40, 30)).setTo(255);
  const cv::Mat3b rendered = reference + cv::Scalar(5, 5, 5);
  ImageSimilarity inside_only;
  inside_only.add(rendered, reference, mask);
  EXPECT_EQ(inside_only.pixels(), 40 * 30);
  EXPECT_NEAR(inside_only.psnrDb(), 10 * std::log10(255.0 * 255.0 / 25), 1e-9);

  // Whatever the pixels outside the mask are, the figures stay.
  cv::Mat3b wild = rendered.clone();
  for (int y = 0; y < wild.rows; ++y) {
    for (int x = 0; x < wild.cols; ++x) {
      if (!mask(y, x)) wild(y, x) = cv::Vec3b((x * 37) % 256, (y * 91) % 256, ((x + y) * 53) % 256);
    }
  }
  ImageSimilarity wild_outside;
  wild_outside.add(wild, reference, mask);
  EXPECT_EQ(wild_outside.pixels(), inside_only.pixels());
  EXPECT_DOUBLE_EQ(wild_outside.psnrDb(), inside_only.psnrDb());
  EXPECT_NEAR(wild_outside.ssim(), inside_only.ssim(), 1e-12);
  EXPECT_FALSE(std::isnan(inside_only.ssim()));

  // Unmasked, the wild pixels do count.
  ImageSimilarity unmasked;
  unmasked.add(wild, reference, everywhere(reference));
  EXPECT_LT(unmasked.psnrDb(), inside_only.psnrDb() - 10);
  EXPECT_LT(unmasked.ssim(), inside_only.ssim() - 0.1);
}

TEST(ImageSimilarity, LeavesSsimUndefinedWhereNoWholeWindowFitsTheMask) {
  const cv::Mat3b image = texturedImage(40, 40);
  cv::Mat1b mask(image.size(), uchar{0});
  mask(cv::Rect(5, 5, 10, 30)).setTo(255);  // 10 wide: no 11 x 11 window inside
  ImageSimilarity similarity;
  similarity.add(image + cv::Scalar(2, 2, 2), image, mask);
  EXPECT_EQ(similarity.pixels(), 300);
  EXPECT_NEAR(similarity.psnrDb(), 10 * std::log10(255.0 * 255.0 / 4), 1e-9);
  EXPECT_TRUE(std::isnan(similarity.ssim()));
}

}  // namespace
}  // namespace hullmap
