// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/census.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace hullmap {

void censusTransform(const cv::Mat& image, CensusImage& census) {
  CV_Assert(image.type() == CV_8UC1 || image.type() == CV_16UC1);
  census.width = image.cols;
  census.height = image.rows;
  census.bits.resize(image.total());  // every bit written below
  constexpr int hw = CensusImage::kHalfWidth, hh = CensusImage::kHalfHeight;
  // In 32-bit integers, whatever the image's depth: a 16-bit window's sum
  // needs them, and one loop serves both depths.
  cv::Mat padded_narrow, padded;
  cv::copyMakeBorder(image, padded_narrow, hh, hh, hw, hw, cv::BORDER_REPLICATE);
  padded_narrow.convertTo(padded, CV_32S);
  // The window's sum rather than its mean: "darker than the mean" is then
  // kBits x pixel < sum, exact in integers, and so unchanged by any gain
  // and offset of the image.
  cv::Mat window_sums;
  cv::boxFilter(padded, window_sums, CV_32S, cv::Size(2 * hw + 1, 2 * hh + 1), cv::Point(-1, -1), false,
                cv::BORDER_REPLICATE);
  const int width = image.cols;
#pragma omp parallel for schedule(static)
  for (int y = 0; y < image.rows; ++y) {
    std::uint64_t* __restrict out = census.bits.data() + static_cast<size_t>(y) * width;
    const std::int32_t* __restrict sum = window_sums.ptr<std::int32_t>(y + hh) + hw;
    // One pass per pixel of the window, in row order (the top-left pixel
    // is the highest bit), over the whole row at once: a loop that vectorises.
    for (int dy = -hh; dy <= hh; ++dy) {
      for (int dx = -hw; dx <= hw; ++dx) {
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

}  // namespace hullmap
