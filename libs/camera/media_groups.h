// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "camera/flat_port.h"

namespace hullmap {

// Frames share what is built from the model once while their water's
// indices stay within this of those it was built for. Fresh water instead
// of sea water (0.0065 of index) moves the default rig's corner pixels by
// about 0.5 px, so 1e-5 moves them by under 0.001 px, far below what the
// matcher resolves.
constexpr double kSharedModelIndexTolerance = 1e-5;

// The largest difference between two media's indices (air, port and water
// of every channel).
double largestIndexDifference(const Media& a, const Media& b);

// Runs of consecutive frames whose water is alike enough to share what is
// built from the model once (a matcher, a table of rays): a run ends where
// a frame's indices differ from its run's first frame's by more than
// `tolerance`. Each run is a list of positions in `media`.
std::vector<std::vector<size_t>> groupByWater(const std::vector<Media>& media, double tolerance);

}  // namespace hullmap
