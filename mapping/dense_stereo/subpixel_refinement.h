// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>

#include "dense_stereo/semi_global_matching.h"
#include "stereo/epipolar_curves.h"

namespace hullmap {

// The matcher's disparities refined on the grey values themselves.
//
// Why: a census keeps only which neighbours are brighter, and on a hull's
// faint paint (a texture of 1.3 to 1.7 % of its brightness, a few grey
// levels) most of what a window could say about where its partner lies
// is in the grey values it throws away. The V fit through three census
// costs then places a match to a few tenths of a disparity (the demo
// dive's median depth error of 1.7 mm at 0.6 m is 0.3 px), and the errors
// of neighbouring frames that see the same paint are alike, so fusing
// them averages little of it away.
//
// How: at each matched pixel, a window of the left image is aligned with
// the right image along the epipolar curve by Gauss-Newton (a
// Lucas-Kanade alignment in one geometric parameter, Lucas and Kanade
// 1981; with a gain and an offset between the cameras, as in Baker and
// Matthews 2004's photometric extension). The right image is sampled
// bilinearly at (x + i - d(i, j), y + j + bend(x, y, d)), where the
// disparity over the window follows the plane fitted to the matcher's
// disparities round the pixel (a hull plate seen at an angle has a
// disparity that changes across the window; fitted over a box of
// 2 slope_radius_px + 1 a side) and only its value at the centre is
// solved for. A refinement that moves further than
// `max_shift_px` from the matcher's disparity, or whose gain is
// implausible, has slid off to another minimum: the matcher's value stays.
struct SubpixelRefinementOptions {
  bool enabled = true;
  // A window of 2 r + 1 pixels a side. On 13 frames of the demo dive, r = 4
  // gives a median error of 0.79 mm (0.82 mm unrefined), r = 8 0.75 mm at
  // 2.3 times the whole pair's time, and the meshes fused from either
  // dive's depth maps score within 0.003 of each other: 4 is enough.
  int window_radius_px = 4;
  int slope_radius_px = 20;    // the box the disparity's plane is fitted over
  int iterations = 3;          // Gauss-Newton steps at most
  double max_shift_px = 1.0;   // from the matcher's disparity
};

// Refines every valid disparity of `matches` in place. `left` and `right`
// are the grey pseudo-rectified images the matcher matched (8-bit, or
// 16-bit in kFineGreyLevels steps); the
// partners lie along `curves` (null: along the rows, as for a pinhole pair
// or the matcher run along rows).
void refineDisparities(const cv::Mat& left, const cv::Mat& right, const EpipolarCurves* curves,
                       const SubpixelRefinementOptions& options, DisparityMap& matches);

}  // namespace hullmap
