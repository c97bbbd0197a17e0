// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/search_bounds.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "dense_stereo/census.h"

namespace hullmap {
namespace {

// The bend at left pixel (x, y) and disparity index d, interpolated between
// the table's nodes as the matcher's costs interpolate it.
float bendAt(const BendTable& bends, int x, int y, int d) {
  const int column = std::min(x / bends.cell_px, bends.columns - 2);
  const int row = std::min(y / bends.cell_px, bends.rows - 2);
  const float fx = std::min(1.0f, static_cast<float>(x - column * bends.cell_px) / bends.cell_px);
  const float fy = std::min(1.0f, static_cast<float>(y - row * bends.cell_px) / bends.cell_px);
  const float above = (1 - fx) * bends.at(column, row)[d] + fx * bends.at(column + 1, row)[d];
  const float below = (1 - fx) * bends.at(column, row + 1)[d] + fx * bends.at(column + 1, row + 1)[d];
  return (1 - fy) * above + fy * below;
}

// Whether the right pixel at column x and fractional row y, and the row
// below it that the matcher's cost blends in, can be matched.
bool matchableAt(const cv::Mat1b& right_matchable, int x, float y) {
  const int upper = static_cast<int>(std::floor(y));
  const int lower = y > upper ? upper + 1 : upper;
  if (x < 0 || x >= right_matchable.cols || upper < 0 || lower >= right_matchable.rows) return false;
  return right_matchable(upper, x) && right_matchable(lower, x);
}

}  // namespace

cv::Mat1b matchablePixels(const cv::Mat& map_x, const cv::Mat& map_y, const ImageSize& raw,
                          const SemiGlobalOptions& options) {
  if (map_x.type() != CV_32FC1 || map_y.type() != CV_32FC1 || map_x.size() != map_y.size()) {
    throw InputError("search bounds: two CV_32FC1 remap tables of one size are needed");
  }
  cv::Mat1b shows(map_x.rows, map_x.cols, static_cast<unsigned char>(0));
  for (int y = 0; y < map_x.rows; ++y) {
    for (int x = 0; x < map_x.cols; ++x) {
      const float u = map_x.at<float>(y, x), v = map_y.at<float>(y, x);
      // Bilinear sampling needs both neighbours inside.
      if (u >= 0 && v >= 0 && u <= raw.width - 1 && v <= raw.height - 1) shows(y, x) = 255;
    }
  }
  // The census window, widened by the blur's reach (OpenCV's Gaussian
  // kernel spans about three sigmas); outside the image counts as border.
  const int blur = static_cast<int>(std::ceil(3 * options.prefilter_sigma_px));
  const int step = options.census_step_px;
  const cv::Size window(2 * (CensusImage::reachX(step) + blur) + 1, 2 * (CensusImage::reachY(step) + blur) + 1);
  cv::Mat1b matchable;
  cv::erode(shows, matchable, cv::getStructuringElement(cv::MORPH_RECT, window), cv::Point(-1, -1), 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  return matchable;
}

void keepMatchesSearchedInsideThePictures(DisparityMap& matches, const cv::Mat1b& left_matchable,
                                          const cv::Mat1b& right_matchable, const BendTable* bends,
                                          const SemiGlobalOptions& options) {
  if (left_matchable.size() != matches.disparity.size() || right_matchable.size() != matches.disparity.size()) {
    throw InputError("search bounds: the matchable pixels and the disparity map differ in size");
  }
  const int first = options.min_disparity, last = options.disparities - 1;  // disparity indices of both ends
#pragma omp parallel for schedule(static)
  for (int y = 0; y < matches.disparity.rows; ++y) {
    for (int x = 0; x < matches.disparity.cols; ++x) {
      if (!std::isfinite(matches.disparity(y, x))) continue;
      bool inside = left_matchable(y, x) != 0;
      for (int d : {0, last}) {
        const float bend = bends ? bendAt(*bends, x, y, d) : 0.0f;
        inside = inside && matchableAt(right_matchable, x - first - d, static_cast<float>(y) + bend);
      }
      if (!inside) {
        matches.disparity(y, x) = std::numeric_limits<float>::quiet_NaN();
        matches.confidence(y, x) = 0;
      }
    }
  }
}

}  // namespace hullmap
