// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>

#include "camera/lens.h"
#include "dense_stereo/semi_global_matching.h"
#include "stereo/epipolar_curves.h"

namespace hullmap {

// A match is only as good as its search. A rectified image does not show
// its raw image everywhere: a wide-angle view, undistorted, leaves black
// borders round a barrel-shaped picture, and a left pixel near the image's
// edges has partners at some disparities that fall on those borders or
// off the right image altogether. When the surface the pixel sees lies
// there, out of the right camera's view, the best of the disparities that
// remain is a wrong match that the matcher's other checks often let
// through (on the demo dive, errors of hundreds of percent along the left
// image's left, top and bottom edges). So a pixel counts only if its whole
// search, from the far end of the range to the near one, runs inside the
// right image's picture.

// The rectified pixels that can be matched: those whose census window
// (after the matcher's blur) shows the raw image, from the remap tables
// that made the rectified image (cv::remap's, CV_32FC1: for each rectified
// pixel the raw pixel it shows). A window that reaches into the black
// border holds an edge that the other image does not have at its partner.
cv::Mat1b matchablePixels(const cv::Mat& map_x, const cv::Mat& map_y, const ImageSize& raw,
                          const SemiGlobalOptions& options);

// Drops (NaN, confidence 0) every match of `matches` at a left pixel that
// cannot be matched, or whose search range (the options' disparities,
// along the curves of `bends`, or along the rows when null) leaves the
// right image's matchable pixels at either end.
void keepMatchesSearchedInsideThePictures(DisparityMap& matches, const cv::Mat1b& left_matchable,
                                          const cv::Mat1b& right_matchable, const BendTable* bends,
                                          const SemiGlobalOptions& options);

}  // namespace hullmap
