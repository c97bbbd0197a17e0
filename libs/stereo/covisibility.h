// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>

#include "stereo/stereo_rig.h"

namespace hullmap {

// Which pixels of the left image show a surface point that the right
// camera sees too: the only pixels a stereo matcher can give a depth.
// From both cameras' true depth maps (z in each camera's frame, metres; 0
// or NaN where none): each left pixel's point, by the exact back
// projection of its green ray at its depth, moved into the right camera,
// projected by the exact forward projection, and compared with the right
// camera's own depth there. It is covisible if it lands inside the right
// image and one of the four right pixels round it sees a surface within
// `tolerance` (a fraction of the depth) of it, not one nearer (an
// occluder) or none at all. The four pixels, not one, because a pixel's
// depth is that of its centre: on a slope or an edge of relief the point
// lies between them.
struct CovisibilityOptions {
  double tolerance = 0.005;  // 3 mm at 0.6 m: relief steps of a weld or a grating bar are larger
};

// 255 where covisible, 0 elsewhere (also where the left depth is missing).
// Throws InputError for maps of another size than the rig's cameras.
cv::Mat1b covisibleMask(const StereoRig& rig, const cv::Mat1f& left_depth, const cv::Mat1f& right_depth,
                        const CovisibilityOptions& options = {});

}  // namespace hullmap
