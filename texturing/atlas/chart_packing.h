// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace hullmap {

// Where a rectangle goes: its page and its top-left corner there.
struct Placement {
  int page = 0, x = 0, y = 0;
};

struct Packing {
  std::vector<Placement> placements;  // per rectangle, in their order
  std::vector<cv::Size> pages;        // each page's used width and height
};

// Rectangles packed onto pages of at most max_px a side, tallest first, by
// the skyline bottom-left rule: each goes where along the page's skyline
// (the lowest free height over each column) its top would be lowest,
// leftmost of equals; a new page when it fits nowhere. Packs tighter than
// shelves, which waste the height over every chart shorter than its
// shelf's first. InputError where a rectangle is larger than a page.
Packing packRectangles(const std::vector<cv::Size>& sizes, int max_px);

}  // namespace hullmap
