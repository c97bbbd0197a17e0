// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <map>
#include <vector>

#include "coverage/surface_frame.h"
#include "dataset/fused_cloud.h"

namespace hullmap {

// A first, automatic estimate of each region's macrofouling cover, for the
// reviewer to confirm or change: the share of the fused cloud's points in
// the region that look like an organism rather than paint. The paint is the
// commonest chromaticity of the whole cloud, (r, g) / (r + g + b) in a
// histogram of 0.01 bins (most of a hull in service is still paint), and
// its brightness the median r + g + b of the points near that colour.
// Three things on a hull are not its paint and not macrofouling either,
// and a plain colour distance counts them all: the slime film, which
// tints and darkens the paint (the Level of Fouling ranks it as 1, below
// any macrofouling); primer and bare steel where the paint has worn, grey
// but, under the water's red-robbing light, seen only a little brighter
// than the paint (on the demo dive a median 1.2 to 1.3 times) where white shells
// are seen half as bright again (1.55 times); and rust stains. So a point
// counts as macrofouling where
// - its chromaticity lies more than `organism_tint` from the paint's,
//   further than a film or a stain moves it: green algae, weed, coloured
//   sponges; or
// - it lies more than `colour_distance` from it and is more than
//   `brighter_than_paint` times as bright: the white and grey calcareous
//   shells of barnacles and tube worms.
// Colour only: on the demo dive the cloud's relief (its height above the
// local paint) does not follow the true cover (README, "Coverage").
struct FoulingEstimateOptions {
  double colour_distance = 0.08;
  double organism_tint = 0.15;
  double brighter_than_paint = 1.2;
};

// A region's estimate is of the part of it that was seen: a sliver along
// the survey's edge may be the region's worst or best part. Where the
// hull is known, so that a region's whole area is, a suggestion from less
// than this share of the region is marked as partly seen for the reviewer.
constexpr double kRegionPartlySeen = 0.5;

struct RegionFouling {
  long points = 0, fouled = 0;
  double coverPercent() const { return points > 0 ? 100.0 * fouled / points : 0.0; }
};

struct FoulingEstimate {
  double paint_red = 0, paint_green = 0;  // the paint's chromaticity
  double paint_brightness = 0;            // its median r + g + b (each channel plus one)
  std::map<int, RegionFouling> regions;   // by SurfaceFrame region
};
FoulingEstimate estimateFouling(const std::vector<FusedPoint>& cloud, const SurfaceFrame& frame,
                                const FoulingEstimateOptions& options = {});

// The Level of Fouling (Floerl et al. 2005) that a macrofouling cover
// gives: 5 above 40 %, 4 above 15 %, 3 above 5 %, 2 from 1 %; below 1 %
// the scale ranks slime, which colour alone does not tell from paint: 1.
int levelOfFoulingOfCover(double cover_percent);

}  // namespace hullmap
