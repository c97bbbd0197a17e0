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
  const int hw = CensusImage::reachX(step_px), hh = CensusImage::reachY(step_px);
  // In 32-bit integers, whatever the image's depth: a 16-bit window's sum
  // needs them, and one loop serves both depths. "Darker than the mean" is
  // kBits x pixel < sum, exact in integers and so unchanged by any gain
  // and offset of the image: the pixels are also kept times kBits.
  cv::Mat padded_narrow, padded, padded_times_bits;
  cv::copyMakeBorder(image, padded_narrow, hh, hh, hw, hw, cv::BORDER_REPLICATE);
  padded_narrow.convertTo(padded, CV_32S);
  padded_narrow.convertTo(padded_times_bits, CV_32S, CensusImage::kBits);
  const int width = image.cols, padded_width = padded.cols;
  // The first 31 samples' bits and the last 32's, each in 32-bit lanes
  // (twice as many to a vector as 64-bit ones), joined at the end.
  constexpr int kLowBits = 32;
#pragma omp parallel
  {
    std::vector<std::int32_t> column_sums(padded_width), window_sums(width);
    std::vector<std::uint32_t> high_bits(width), low_bits(width);
#pragma omp for schedule(static)
    for (int y = 0; y < image.rows; ++y) {
      // The window's sum, separably: each column's 7 samples, then 9 such columns.
      std::int32_t* __restrict columns = column_sums.data();
      std::fill(column_sums.begin(), column_sums.end(), 0);
      for (int dy = -hh; dy <= hh; dy += step_px) {
        const std::int32_t* __restrict row = padded.ptr<std::int32_t>(y + hh + dy);
        for (int x = 0; x < padded_width; ++x) columns[x] += row[x];
      }
      std::int32_t* __restrict sum = window_sums.data();
      std::fill(window_sums.begin(), window_sums.end(), 0);
      for (int dx = -hw; dx <= hw; dx += step_px) {
        const std::int32_t* __restrict column = columns + hw + dx;
        for (int x = 0; x < width; ++x) sum[x] += column[x];
      }
      // One pass per sample of the window, in row order (the top-left
      // sample is the highest bit), over the whole row at once: a loop
      // that vectorises.
      std::uint32_t* __restrict high = high_bits.data();
      std::uint32_t* __restrict low = low_bits.data();
      std::fill(high_bits.begin(), high_bits.end(), 0);
      std::fill(low_bits.begin(), low_bits.end(), 0);
      int sample = 0;
      for (int dy = -hh; dy <= hh; dy += step_px) {
        for (int dx = -hw; dx <= hw; dx += step_px, ++sample) {
          const std::int32_t* __restrict pixel = padded_times_bits.ptr<std::int32_t>(y + hh + dy) + hw + dx;
          std::uint32_t* __restrict bits = sample < CensusImage::kBits - kLowBits ? high : low;
          for (int x = 0; x < width; ++x) bits[x] = bits[x] << 1 | static_cast<std::uint32_t>(pixel[x] < sum[x]);
        }
      }
      std::uint64_t* __restrict out = census.bits.data() + static_cast<size_t>(y) * width;
      for (int x = 0; x < width; ++x) out[x] = static_cast<std::uint64_t>(high[x]) << kLowBits | low[x];
    }
  }
}

}  // namespace hullmap
