// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace hullmap {

// The census transform (Zabih & Woodfill 1994) over 9 x 7 samples, in its
// "modified" form (Fröba & Ernst 2004): one bit per sample of the window,
// the centre's included, set where the sample is darker than the samples'
// mean. It compares only the order of intensities, so that the uneven
// lighting of an underwater scene (a lamp's falloff, the water's veil)
// changes no bit unless it reverses an order; and against the mean rather
// than the centre pixel, sensor noise in that one pixel no longer flips
// every bit at once (on 3 frames of the simulator's demo dive, with the
// matcher's defaults: depth for 46 % of the pixels instead of 37 %, and
// fewer of them more than 1 % off, 20.1 % instead of 21.3 %).
//
// The samples lie `step_px` pixels apart (a sparse census; Fife &
// Archibald 2013 compare such patterns): on a blurred image neighbouring
// pixels say nearly the same, and samples further apart each add something
// of their own while the census stays 63 bits (semi_global_matching.h says
// what it gained). Pixels whose window leaves the image see the border pixel
// repeated.
struct CensusImage {
  static constexpr int kHalfWidth = 4, kHalfHeight = 3;  // in samples
  static constexpr int kBits = (2 * kHalfWidth + 1) * (2 * kHalfHeight + 1);  // 63
  // How far the window reaches from its centre, px, with its samples
  // `step_px` apart.
  static constexpr int reachX(int step_px) { return kHalfWidth * step_px; }
  static constexpr int reachY(int step_px) { return kHalfHeight * step_px; }
  int width = 0, height = 0;
  std::vector<std::uint64_t> bits;  // row by row

  const std::uint64_t* row(int y) const { return bits.data() + static_cast<size_t>(y) * width; }
};

// `image`: 8 or 16-bit grey (CV_8UC1, CV_16UC1); `step_px` at least 1
// (InputError otherwise). Parallel over rows. Into `census`, whose memory
// is reused when it is large enough.
void censusTransform(const cv::Mat& image, CensusImage& census, int step_px = 1);
inline CensusImage censusTransform(const cv::Mat& image, int step_px = 1) {
  CensusImage census;
  censusTransform(image, census, step_px);
  return census;
}

}  // namespace hullmap
