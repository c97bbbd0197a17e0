// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "dataset/fused_cloud.h"

namespace hullmap {

// The points in each cube of side `spacing_m` (a grid fixed to the world's
// origin) averaged into one: position, colour and confidence their means
// weighted by confidence, normal their weighted sum made unit, views the
// most any of them had; in the order each cube's first point came.
// Interpolating methods need points that are noisy by less than their
// spacing: the demo dive's fused points lie 1 mm apart with a standard
// deviation of about 2 mm across the surface, and advancing front spent
// 330 s on a million of them, folding through the noise. Averaging n
// points divides their noise by the square root of n. `spacing_m` 0: as they are.
std::vector<FusedPoint> thinToSpacing(const std::vector<FusedPoint>& points, double spacing_m);

}  // namespace hullmap
