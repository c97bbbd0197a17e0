// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/census.h"

#include <opencv2/core.hpp>
#include <vector>

#include "core/error.h"

namespace hullmap {

void censusTransform(const cv::Mat& image, CensusImage& census, int step_px) {
  CV_Assert(image.type() == CV_8UC1 || image.type() == CV_16UC1);
  if (step_px < 1) throw InputError("census: a step of at least 1 px between the window's samples");
  census.width = image.cols;
  census.height = image.rows;
  census.bits.resize(image.total());  // every bit written below
  const int step = step_px;
  const int hw = CensusImage::kHalfWidth * step, hh = CensusImage::kHalfHeight * step;  // the reach, px
  // In 32-bit integers, whatever the image's depth: a 16-bit window's sum
  // needs them, and one loop serves both depths.
  cv::Mat padded_narrow, padded;
  cv::copyMakeBorder(image, padded_narrow, hh, hh, hw, hw, cv::BORDER_REPLICATE);
  padded_narrow.convertTo(padded, CV_32S);
  const int width = image.cols, padded_width = padded.cols;
#pragma omp parallel
  {
    std::vector<std::int32_t> column_sums(padded_width), window_sums(width);
#pragma omp for schedule(static)
    for (int y = 0; y < image.rows; ++y) {
      // The samples' sum rather than their mean: "darker than the mean" is
      // then kBits x pixel < sum, exact in integers, and so unchanged by
      // any gain and offset of the image. Separably: each column's 7
      // samples, then 9 such columns.
      std::int32_t* __restrict columns = column_sums.data();
      std::fill(column_sums.begin(), column_sums.end(), 0);
      for (int dy = -hh; dy <= hh; dy += step) {
        const std::int32_t* __restrict row = padded.ptr<std::int32_t>(y + hh + dy);
        for (int x = 0; x < padded_width; ++x) columns[x] += row[x];
      }
      std::int32_t* __restrict sum = window_sums.data();
      std::fill(window_sums.begin(), window_sums.end(), 0);
      for (int dx = -hw; dx <= hw; dx += step) {
        const std::int32_t* __restrict column = columns + hw + dx;
        for (int x = 0; x < width; ++x) sum[x] += column[x];
      }
      std::uint64_t* __restrict out = census.bits.data() + static_cast<size_t>(y) * width;
      // One pass per sample of the window, in row order (the top-left
      // sample is the highest bit), over the whole row at once: a loop
      // that vectorises.
      for (int dy = -hh; dy <= hh; dy += step) {
        for (int dx = -hw; dx <= hw; dx += step) {
          const std::int32_t* __restrict pixel = padded.ptr<std::int32_t>(y + hh + dy) + hw + dx;
          // The first pass starts the bits afresh (the row holds the last image's).
          const std::uint64_t keep = dy == -hh && dx == -hw ? 0 : ~std::uint64_t{0};
          for (int x = 0; x < width; ++x) {
            const bool darker = CensusImage::kBits * pixel[x] < sum[x];
            out[x] = (out[x] & keep) << 1 | static_cast<std::uint64_t>(darker);
          }
        }
      }
    }
  }
}

}  // namespace hullmap
