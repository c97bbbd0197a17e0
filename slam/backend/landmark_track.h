// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace hullmap {

// Where a landmark was seen in a keyframe other than its own: the pixel
// its window of its own keyframe's image was found at (patch alignment).
struct KeyframeSighting {
  int keyframe = 0;  // the keyframe's index among the dive's keyframes
  int side = 0;      // 0: left image, 1: right
  Eigen::Vector2d pixel;
};

// One landmark as the whole dive saw it: stereo feature `feature` of
// keyframe `keyframe` (seen there at its corner and its stereo partner),
// and its sightings in other keyframes (the sliding window's neighbours,
// the loop closures' revisits). What the global bundle adjustment is made of.
struct LandmarkTrack {
  int keyframe = 0;
  size_t feature = 0;
  std::vector<KeyframeSighting> sightings;
};

}  // namespace hullmap
