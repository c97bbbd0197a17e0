// SPDX-License-Identifier: GPL-3.0-or-later
#include "heat_map.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

namespace hullmap::cli {
namespace {

// A depth map's preview: a plane from 0.55 to 0.65 m, and a few wild
// pixels at 3.5 m that a matcher leaves.
ImageField depthField() {
  ImageField field{200, 100, 1, {}};
  for (int r = 0; r < field.rows; ++r) {
    for (int c = 0; c < field.columns; ++c) field.values.push_back(0.55f + 0.1f * c / (field.columns - 1));
  }
  for (int c = 0; c < 10; ++c) field.values[c] = 3.5f;
  return field;
}

// The colour distance between the preview's pixels at the plane's near
// end and its middle (the map starts 40 px below the top, one pixel a value).
double contrast(const std::string& path) {
  const cv::Mat3b png = cv::imread(path, cv::IMREAD_COLOR);
  const cv::Vec3b near = png(90, 0), middle = png(90, 100);
  return cv::norm(cv::Vec3d(near[0], near[1], near[2]) - cv::Vec3d(middle[0], middle[1], middle[2]));
}

TEST(HeatMap, ADepthPreviewSpansTheFramesOwnRange) {
  const std::filesystem::path folder = std::filesystem::temp_directory_path() / ("hullmap-heat-" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  const std::string from_zero = (folder / "zero.png").string(), own = (folder / "own.png").string();
  writeHeatMapPng(from_zero, depthField(), "depth", "m", ExistingFile::kKeep);
  writeHeatMapPng(own, depthField(), "depth", "m", ExistingFile::kKeep, HeatMapScale::kOwnRange);
  // From zero to the wild 3.5 m the plane is nearly one colour; on its own
  // range it runs through the colour map.
  EXPECT_LT(contrast(from_zero), 40.0);
  EXPECT_GT(contrast(own), 150.0);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace hullmap::cli
