// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <opencv2/core.hpp>
#include <optional>

namespace hullmap {

// Channel `channel` of an 8-bit image of `Channels` channels at the
// sub-pixel position (x, y), pixel centres at integers, bilinear; nullopt
// where the 2 x 2 neighbourhood leaves the image.
template <int Channels>
std::optional<float> bilinearSample(const cv::Mat_<cv::Vec<uchar, Channels>>& image, double x, double y, int channel) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (!(x0 >= 0 && y0 >= 0 && x0 + 1 < image.cols && y0 + 1 < image.rows)) return std::nullopt;
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const auto at = [&](int row, int column) { return static_cast<float>(image(row, column)[channel]); };
  const float upper = at(y0, x0) + fx * (at(y0, x0 + 1) - at(y0, x0));
  const float lower = at(y0 + 1, x0) + fx * (at(y0 + 1, x0 + 1) - at(y0 + 1, x0));
  return upper + fy * (lower - upper);
}

}  // namespace hullmap
