// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <map>
#include <vector>

#include "coverage/surface_frame.h"
#include "dataset/fused_cloud.h"

namespace hullmap {

// A first, automatic estimate of each region's macrofouling cover, for the
// reviewer to confirm or change: the share of the fused cloud's points in
// the region whose colour is not the paint's. The paint's colour is the
// commonest chromaticity of the whole cloud, (r, g) / (r + g + b) in a
// histogram of 0.01 bins (most of a hull in service is still paint), and
// a point is fouled where its chromaticity lies more than
// `colour_distance` from it: green algae and tube worms, white and grey
// shells on a red, blue or black antifouling alike. Colour only: on the
// demo dive the cloud's relief (its height above the local paint) does
// not follow the true cover (README, "Coverage").
struct FoulingEstimateOptions {
  double colour_distance = 0.08;
};

struct RegionFouling {
  long points = 0, fouled = 0;
  double coverPercent() const { return points > 0 ? 100.0 * fouled / points : 0.0; }
};

struct FoulingEstimate {
  double paint_red = 0, paint_green = 0;  // the paint's chromaticity
  std::map<int, RegionFouling> regions;   // by SurfaceFrame region
};
FoulingEstimate estimateFouling(const std::vector<FusedPoint>& cloud, const SurfaceFrame& frame,
                                const FoulingEstimateOptions& options = {});

// The Level of Fouling (Floerl et al. 2005) that a macrofouling cover
// gives: 5 above 40 %, 4 above 15 %, 3 above 5 %, 2 from 1 %; below 1 %
// the scale ranks slime, which colour alone does not tell from paint: 1.
int levelOfFoulingOfCover(double cover_percent);

}  // namespace hullmap
