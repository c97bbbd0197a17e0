// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

namespace hullmap {

// Where a small window of one image lies in another, to a hundredth of a
// pixel: Lucas and Kanade's alignment (1981) in a shift, with a gain and
// an offset between the two (the equalisation and the light differ from
// frame to frame), by Gauss-Newton from a starting guess. Corners found
// again in the next frame are not the same point to better than a pixel
// or so (their detector's grid and scales); the window they were found
// in, found again, is.
struct PatchAlignmentOptions {
  int radius_px = 6;          // a window of 2 r + 1 a side
  int iterations = 12;
  double max_shift_px = 3.0;  // from the starting guess; further is another minimum
  double min_correlation = 0.8;
};

// The pixel of `to` that shows what `from` shows at `at`, starting from
// `guess`; nothing where the window leaves either image, the alignment
// does not settle, slides too far or the windows do not correlate.
std::optional<Eigen::Vector2d> alignPatch(const cv::Mat1f& from, const Eigen::Vector2d& at, const cv::Mat1f& to,
                                          const Eigen::Vector2d& guess, const PatchAlignmentOptions& options = {});

}  // namespace hullmap
