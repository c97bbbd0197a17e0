// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/image_codecs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "core/error.h"

namespace hullmap {
namespace {

// OpenCV's decoders and encoders stand for the other programs a user
// opens the files with: what hullmap writes they read as it was, and what
// they write hullmap reads as they meant it (channel order, 16-bit byte
// order, palettes and compression included).

cv::Mat noise(int type, unsigned seed) {
  cv::Mat image(37, 53, type);  // odd sizes: no row happens to be aligned
  cv::RNG random(seed);
  if (image.depth() == CV_32F) {
    random.fill(image, cv::RNG::NORMAL, 0.6, 0.2);  // a depth map's metres
  } else {
    random.fill(image, cv::RNG::UNIFORM, 0, image.depth() == CV_16U ? 65536 : 256);
  }
  return image;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() && cv::norm(a, b, cv::NORM_INF) == 0;
}

cv::Mat decodedByOpenCv(const std::string& bytes) {
  return cv::imdecode(std::vector<uchar>(bytes.begin(), bytes.end()), cv::IMREAD_UNCHANGED);
}

std::vector<uchar> encodedByOpenCv(const std::string& extension, const cv::Mat& image, const std::vector<int>& parameters = {}) {
  std::vector<uchar> bytes;
  EXPECT_TRUE(cv::imencode(extension, image, bytes, parameters));
  return bytes;
}

TEST(ImageCodecs, PngsRoundTripAndReadTheSameInOpenCv) {
  for (const int type : {CV_8UC1, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    SCOPED_TRACE(type);
    const cv::Mat image = noise(type, 1);
    const std::string ours = encodePng(image);
    std::string problem;
    const cv::Mat back = decodePng(reinterpret_cast<const uchar*>(ours.data()), ours.size(), problem);
    EXPECT_EQ(problem, "");
    EXPECT_TRUE(same(back, image));
    EXPECT_TRUE(same(decodedByOpenCv(ours), image));
    const std::vector<uchar> theirs = encodedByOpenCv(".png", image);
    EXPECT_TRUE(same(decodePng(theirs.data(), theirs.size(), problem), image));
  }
}

TEST(ImageCodecs, ExpandsOneBitPngsAndPalettes) {
  cv::Mat1b bilevel = noise(CV_8UC1, 2) > 128;  // 0 or 255
  const std::vector<uchar> one_bit = encodedByOpenCv(".png", bilevel, {cv::IMWRITE_PNG_BILEVEL, 1});
  std::string problem;
  EXPECT_TRUE(same(decodePng(one_bit.data(), one_bit.size(), problem), bilevel));
  EXPECT_EQ(problem, "");
  // A hand-made 2 x 1 palette PNG (red, then blue), checked against OpenCV's reading.
  const std::vector<uchar> palette = {  // written with Python's zlib and CRC-32
      0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52, 0x00, 0x00,
      0x00, 0x02, 0x00, 0x00, 0x00, 0x01, 0x08, 0x03, 0x00, 0x00, 0x00, 0xc3, 0xfc, 0x8f, 0xb8, 0x00, 0x00, 0x00,
      0x06, 0x50, 0x4c, 0x54, 0x45, 0xff, 0x00, 0x00, 0x00, 0x00, 0xff, 0x6c, 0xa1, 0xfd, 0x8e, 0x00, 0x00, 0x00,
      0x0b, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9c, 0x63, 0x60, 0x60, 0x04, 0x00, 0x00, 0x04, 0x00, 0x02, 0xbf, 0x7a,
      0x3f, 0x4a, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  const cv::Mat decoded = decodePng(palette.data(), palette.size(), problem);
  ASSERT_EQ(problem, "");
  EXPECT_TRUE(same(decoded, cv::imdecode(palette, cv::IMREAD_UNCHANGED)));
  ASSERT_EQ(decoded.type(), CV_8UC3);
  EXPECT_EQ(decoded.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 255));  // red, in OpenCV's order
  EXPECT_EQ(decoded.at<cv::Vec3b>(0, 1), cv::Vec3b(255, 0, 0));
}

TEST(ImageCodecs, ReadsJpegsAsOpenCvDoes) {
  for (const int type : {CV_8UC1, CV_8UC3}) {
    SCOPED_TRACE(type);
    cv::Mat image;
    cv::GaussianBlur(noise(type, 3), image, {0, 0}, 2.0);  // photograph-like, for the DCT
    const std::vector<uchar> jpeg = encodedByOpenCv(".jpg", image, {cv::IMWRITE_JPEG_QUALITY, 90});
    std::string problem;
    const cv::Mat ours = decodeJpeg(jpeg.data(), jpeg.size(), problem);
    EXPECT_EQ(problem, "");
    EXPECT_TRUE(same(ours, cv::imdecode(jpeg, cv::IMREAD_UNCHANGED)));
    EXPECT_LT(cv::norm(ours, image, cv::NORM_L1) / image.total() / image.channels(), 3.0);  // it is the picture
  }
}

TEST(ImageCodecs, WritesJpegsOpenCvReadsAsThePicture) {
  cv::Mat image;
  cv::GaussianBlur(noise(CV_8UC3, 4), image, {0, 0}, 2.0);
  const std::string jpeg = encodeJpeg(image, 90);
  const cv::Mat read = cv::imdecode(std::vector<uchar>(jpeg.begin(), jpeg.end()), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(read.type(), CV_8UC3);
  EXPECT_LT(cv::norm(read, image, cv::NORM_L1) / image.total() / image.channels(), 3.0);
  std::string problem;
  EXPECT_TRUE(same(decodeJpeg(reinterpret_cast<const uchar*>(jpeg.data()), jpeg.size(), problem), read));
  // Smaller at a lower quality; grey and 16-bit images are refused.
  EXPECT_LT(encodeJpeg(image, 50).size(), jpeg.size());
  EXPECT_THROW(encodeJpeg(cv::Mat1b(8, 8, uchar(0)), 90), InputError);
  EXPECT_THROW(encodeJpeg(image, 0), InputError);
}

TEST(ImageCodecs, TiffMapsRoundTripAndReadTheSameInOpenCv) {
  for (const int type : {CV_32FC1, CV_8UC1, CV_16UC1}) {
    SCOPED_TRACE(type);
    const cv::Mat image = noise(type, 4);
    const std::string ours = encodeTiff(image);
    std::string problem;
    EXPECT_TRUE(same(decodeTiff(reinterpret_cast<const uchar*>(ours.data()), ours.size(), problem), image));
    EXPECT_EQ(problem, "");
    EXPECT_TRUE(same(decodedByOpenCv(ours), image));
    // OpenCV compresses its TIFFs (LZW where it can).
    const std::vector<uchar> theirs = encodedByOpenCv(".tiff", image);
    EXPECT_TRUE(same(decodeTiff(theirs.data(), theirs.size(), problem), image));
    EXPECT_EQ(problem, "");
  }
  // NaN and infinity are a map's own values: kept as they are.
  cv::Mat1f special(2, 2, 0.5f);
  special(0, 0) = NAN;
  special(1, 1) = INFINITY;
  const std::string bytes = encodeTiff(special);
  std::string problem;
  const cv::Mat1f back = decodeTiff(reinterpret_cast<const uchar*>(bytes.data()), bytes.size(), problem);
  ASSERT_EQ(back.size(), special.size());
  EXPECT_TRUE(std::isnan(back(0, 0)));
  EXPECT_EQ(back(1, 1), INFINITY);
  EXPECT_EQ(back(0, 1), 0.5f);
}

TEST(ImageCodecs, NamesWhatIsWrongWithABrokenFile) {
  const std::string png = encodePng(noise(CV_8UC3, 5));
  std::string problem;
  EXPECT_TRUE(decodePng(reinterpret_cast<const uchar*>(png.data()), png.size() / 2, problem).empty());
  EXPECT_NE(problem.find("cannot be decoded"), std::string::npos) << problem;
  std::string corrupt = png;
  corrupt[40] = static_cast<char>(corrupt[40] ^ 0x55);  // inside the first chunk's data: a bad CRC
  problem.clear();
  EXPECT_TRUE(decodePng(reinterpret_cast<const uchar*>(corrupt.data()), corrupt.size(), problem).empty());
  EXPECT_FALSE(problem.empty());

  const std::string garbage = "II*\0garbage, not a directory";
  problem.clear();
  EXPECT_TRUE(decodeTiff(reinterpret_cast<const uchar*>(garbage.data()), garbage.size(), problem).empty());
  EXPECT_NE(problem.find("cannot be decoded"), std::string::npos) << problem;
  const std::string colour = [] {
    std::vector<uchar> bytes;
    cv::imencode(".tiff", cv::Mat3b(4, 4, cv::Vec3b(1, 2, 3)), bytes);
    return std::string(bytes.begin(), bytes.end());
  }();
  problem.clear();
  EXPECT_TRUE(decodeTiff(reinterpret_cast<const uchar*>(colour.data()), colour.size(), problem).empty());
  EXPECT_NE(problem.find("3 channels"), std::string::npos) << problem;

  // A JPEG cut off inside its tables (a cut inside the picture's data
  // decodes to grey: readImageFile checks the end marker for that).
  const std::vector<uchar> jpeg = encodedByOpenCv(".jpg", noise(CV_8UC3, 6));
  problem.clear();
  EXPECT_TRUE(decodeJpeg(jpeg.data(), 100, problem).empty());
  EXPECT_NE(problem.find("cannot be decoded"), std::string::npos) << problem;
  EXPECT_THROW(encodePng(cv::Mat1f(2, 2)), std::runtime_error);
  EXPECT_THROW(encodeTiff(cv::Mat3b(2, 2)), std::runtime_error);
}

}  // namespace
}  // namespace hullmap
