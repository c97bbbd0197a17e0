// SPDX-License-Identifier: GPL-3.0-or-later
#include "selection/view_selection.h"

namespace hullmap {

std::vector<int> largestViewPerFace(const std::vector<std::vector<FaceView>>& visible) {
  std::vector<int> label(visible.size(), kNoView);
  for (size_t f = 0; f < visible.size(); ++f) {
    float largest = 0;
    for (const FaceView& candidate : visible[f]) {
      if (candidate.projected_area_px2 > largest) {
        largest = candidate.projected_area_px2;
        label[f] = static_cast<int>(candidate.view);
      }
    }
  }
  return label;
}

}  // namespace hullmap
