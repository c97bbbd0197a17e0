// SPDX-License-Identifier: GPL-3.0-or-later
#include "atlas/chart_packing.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "core/error.h"

namespace hullmap {
namespace {

// A page's skyline: runs of columns and the height filled below each run,
// left to right, covering the page's width.
class Skyline {
 public:
  explicit Skyline(int width) : runs_{{0, width, 0}} {}

  // The lowest top-left corner (y, then x) where a w x h rectangle fits
  // under `max_height`; false where it fits nowhere.
  bool lowestFit(int w, int h, int max_height, int& best_x, int& best_y) const {
    bool found = false;
    for (size_t first = 0; first < runs_.size(); ++first) {
      // The rectangle's left edge at this run's start: it rests on the
      // highest run it spans.
      const int x = runs_[first].x;
      if (x + w > width()) break;
      int y = 0;
      for (size_t r = first; r < runs_.size() && runs_[r].x < x + w; ++r) y = std::max(y, runs_[r].height);
      if (y + h > max_height) continue;
      if (!found || y < best_y || (y == best_y && x < best_x)) {
        best_x = x;
        best_y = y;
        found = true;
      }
    }
    return found;
  }

  // Raises the columns x to x + w to `top`.
  void fill(int x, int w, int top) {
    std::vector<Run> runs;
    for (const Run& run : runs_) {
      const int end = run.x + run.width;
      if (end <= x || run.x >= x + w) {
        runs.push_back(run);
        continue;
      }
      if (run.x < x) runs.push_back({run.x, x - run.x, run.height});
      if (end > x + w) runs.push_back({x + w, end - (x + w), run.height});
    }
    runs.push_back({x, w, top});
    std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) { return a.x < b.x; });
    // Neighbouring runs of one height are one.
    runs_.clear();
    for (const Run& run : runs) {
      if (!runs_.empty() && runs_.back().height == run.height) {
        runs_.back().width += run.width;
      } else {
        runs_.push_back(run);
      }
    }
  }

 private:
  struct Run {
    int x, width, height;
  };
  int width() const { return runs_.back().x + runs_.back().width; }
  std::vector<Run> runs_;
};

}  // namespace

Packing packRectangles(const std::vector<cv::Size>& sizes, int max_px) {
  std::vector<size_t> order(sizes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return sizes[a].height != sizes[b].height ? sizes[a].height > sizes[b].height : sizes[a].width > sizes[b].width;
  });
  Packing packing;
  packing.placements.resize(sizes.size());
  std::vector<Skyline> skylines;
  for (const size_t i : order) {
    const cv::Size& size = sizes[i];
    if (size.width > max_px || size.height > max_px) {
      throw InputError("a chart of " + std::to_string(size.width) + " x " + std::to_string(size.height) +
                       " px does not fit on a page of --max-texture-px " + std::to_string(max_px));
    }
    // The earliest page where it fits, else a new one.
    int x = 0, y = 0;
    size_t page = 0;
    while (page < skylines.size() && !skylines[page].lowestFit(size.width, size.height, max_px, x, y)) ++page;
    if (page == skylines.size()) {
      skylines.emplace_back(max_px);
      packing.pages.emplace_back(0, 0);
      skylines.back().lowestFit(size.width, size.height, max_px, x, y);
    }
    skylines[page].fill(x, size.width, y + size.height);
    packing.placements[i] = {static_cast<int>(page), x, y};
    cv::Size& used = packing.pages[page];
    used.width = std::max(used.width, x + size.width);
    used.height = std::max(used.height, y + size.height);
  }
  return packing;
}

}  // namespace hullmap
