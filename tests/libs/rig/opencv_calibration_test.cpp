// SPDX-License-Identifier: GPL-3.0-or-later
#include "rig/opencv_calibration.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "core/error.h"
#include "rig/default_rig.h"
#include "support/temporary_folder.h"

namespace hullmap {
namespace {

class OpenCvImport : public testing_support::TemporaryFolderTest {
 protected:
  // A calibration as cv::stereoCalibrate writes it, T in millimetres.
  std::string write(const std::function<void(cv::FileStorage&)>& extra = nullptr, bool with_m2 = true) {
    const std::string path = root_.string() + "/stereo.yml";
    cv::FileStorage storage(path, cv::FileStorage::WRITE);
    storage << "M1" << (cv::Mat_<double>(3, 3) << 430.1, 0, 511.2, 0, 430.9, 383.4, 0, 0, 1);
    storage << "D1" << (cv::Mat_<double>(1, 5) << -0.1, 0.02, 0.001, -0.002, 0.003);
    if (with_m2) storage << "M2" << (cv::Mat_<double>(3, 3) << 431.0, 0, 509.0, 0, 431.5, 385.0, 0, 0, 1);
    storage << "D2" << (cv::Mat_<double>(1, 5) << -0.11, 0.021, 0.0, 0.0, 0.0);
    const double a = 0.01;
    storage << "R" << (cv::Mat_<double>(3, 3) << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a));
    storage << "T" << (cv::Mat_<double>(3, 1) << -120.7, 0.3, 0.5);
    if (extra) extra(storage);
    return path;
  }
};

TEST_F(OpenCvImport, TakesTheInAirPartAndKeepsTheTemplatePorts) {
  OpenCvImportOptions options;
  options.metres_per_unit = 0.001;
  options.image_size = ImageSize{1024, 768};
  const StereoRig rig = importOpenCvStereo(write(), defaultRig(), options);
  EXPECT_DOUBLE_EQ(rig.left.lens().intrinsics().fx, 430.1);
  EXPECT_DOUBLE_EQ(rig.right.lens().intrinsics().cy, 385.0);
  EXPECT_DOUBLE_EQ(rig.left.lens().distortion().coefficients[4], 0.003);  // k3
  EXPECT_NEAR(rig.right_from_left.translation.x(), -0.1207, 1e-15);
  EXPECT_NEAR(Eigen::AngleAxisd(rig.right_from_left.rotation).angle(), 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(rig.left.port().thickness_m, defaultRig().left.port().thickness_m);
}

TEST_F(OpenCvImport, ReadsTheImageSizeFromTheFile) {
  OpenCvImportOptions options;
  options.metres_per_unit = 0.001;
  const std::string path = write([](cv::FileStorage& s) { s << "image_width" << 1280 << "image_height" << 960; });
  EXPECT_EQ(importOpenCvStereo(path, defaultRig(), options).left.imageSize().width, 1280);
}

TEST_F(OpenCvImport, NamesWhatIsWrong) {
  auto message = [&](const std::string& path, OpenCvImportOptions options) -> std::string {
    try {
      importOpenCvStereo(path, defaultRig(), options);
    } catch (const InputError& error) {
      return error.what();
    }
    return "(no error)";
  };
  OpenCvImportOptions millimetres;
  millimetres.metres_per_unit = 0.001;
  millimetres.image_size = ImageSize{1024, 768};
  OpenCvImportOptions metres = millimetres;
  metres.metres_per_unit = 1.0;
  EXPECT_NE(message(write(), metres).find("T: a baseline of 120.7"), std::string::npos);
  EXPECT_NE(message(write(nullptr, false), millimetres).find("M2: missing"), std::string::npos);
  OpenCvImportOptions no_size = millimetres;
  no_size.image_size = ImageSize{};
  EXPECT_NE(message(write(), no_size).find("image size"), std::string::npos);
  OpenCvImportOptions fisheye = millimetres;
  fisheye.distortion_model = DistortionModel::kFisheye;
  EXPECT_NE(message(write(), fisheye).find("D1: the fisheye model needs 4"), std::string::npos);
  EXPECT_NE(message(root_.string() + "/missing.yml", millimetres).find("missing.yml"), std::string::npos);
  // Not a camera matrix, and a distortion that is no matrix at all.
  const std::string scaled = write([](cv::FileStorage& s) {
    s << "M2" << (cv::Mat_<double>(3, 3) << 431.0, 0, 509.0, 7, 431.5, 385.0, 0, 0, 2);
  }, false);
  EXPECT_NE(message(scaled, millimetres).find("M2: not a camera matrix"), std::string::npos);
  const std::string sequence = root_.string() + "/sequence.yml";
  {
    cv::FileStorage storage(sequence, cv::FileStorage::WRITE);
    storage << "R" << cv::Mat::eye(3, 3, CV_64F);
    storage << "T" << (cv::Mat_<double>(3, 1) << -120.7, 0, 0);
    storage << "M1" << "[" << 1 << 2 << "]";
    storage << "D1" << (cv::Mat_<double>(1, 5) << 0, 0, 0, 0, 0);
    storage << "M2" << cv::Mat::eye(3, 3, CV_64F);
    storage << "D2" << (cv::Mat_<double>(1, 5) << 0, 0, 0, 0, 0);
  }
  EXPECT_NE(message(sequence, millimetres).find("M1: "), std::string::npos);
}

}  // namespace
}  // namespace hullmap
