// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "fusion/multi_view_fusion.h"

namespace hullmap {

// The points in each cube of side `voxel_m` (a grid fixed to the world's
// origin, so that tiles cut along the same planes) merged into one, by
// their weights; in the order each cube's first point came. A hash of the
// occupied cubes, not a dense grid: PCL's VoxelGrid returns its input
// unfiltered, with only a warning, once its grid has more than 2^31 cells
// (PCL issues 585 and 4365), a cube of 1.29 m at 1 mm. `voxel_m` 0: as they are.
std::vector<MergedObservation> mergeVoxels(const std::vector<MergedObservation>& points, double voxel_m);

}  // namespace hullmap
