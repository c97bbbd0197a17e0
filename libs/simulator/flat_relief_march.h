// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>

#include "core/lanes.h"
#include "simulator/surface_atlas.h"

namespace hullmap {

// A ray over a flat part of the hull (its side or its bottom) in surface
// coordinates, where they change linearly along it: u and v are x and s in
// grid cells (metres / SurfaceAtlas::kSpacingM), height in metres, each at
// the ray's parameter 0 and its rate per unit of the parameter.
struct FlatPartRay {
  double u, v, height;
  double u_rate, v_rate, height_rate;
};

struct FlatPartBounds {
  double v_low, v_high;        // the flat part, in grid cells along s
  double u_end, v_end;         // the atlas covers [0, u_end) x [0, v_end)
  double highest_m, lowest_m;  // below and above all relief
  double give_up;              // the parameter beyond which the ray is not followed
};

struct FlatPartCrossing {
  enum class Outcome { kHit, kMiss, kLeftPart };
  Outcome outcome;
  double t;  // the crossing (kHit), or where the ray left the flat part (kLeftPart)
  // At the crossing: its surface coordinates, and the atlas there with its albedo.
  double x = 0, s = 0;
  SurfaceAtlas::Sample surface{};
};

// The first crossing of the ray with the atlas' triangulated relief, from
// parameter 0, where the ray is above it. Over a flat part the relief under
// the ray is one plane between two crossings of the triangles' edges, and so
// is the ray's height: a digital differential analyser walks the ray from
// edge to edge, and one division gives the crossing exactly. Blocks whose
// highest relief the ray clears are skipped without reading the relief.
FlatPartCrossing marchOverFlatPart(const SurfaceAtlas& atlas, const FlatPartRay& ray, const FlatPartBounds& bounds);

// Rays over flat parts, one per lane (core/lanes.h), each on its own part:
// the side or the bottom.
struct FlatPartRayLanes {
  Lanes u, v, height;
  Lanes u_rate, v_rate, height_rate;
};
struct FlatPartBoundsLanes {
  Lanes v_low, v_high;
  double u_end, v_end;
  double highest_m, lowest_m;
  Lanes give_up;
};
// The lanes' outcomes: hit, left the part, or (the other lanes marched)
// missed. At a hit, its s and the atlas there, as TileView::sample gives
// them: the slopes of the relief and the albedo, red, green and blue.
struct FlatPartCrossingLanes {
  LaneMask hit, left_part;
  Lanes t, s;
  Lanes slope_x, slope_s;
  std::array<Lanes, 3> albedo;
};

// marchOverFlatPart for the lanes of `active`, side by side: each lane
// takes the steps its ray would take alone, with the same arithmetic, so
// that it comes to the same crossing; a lane that is done waits for the
// others. A single ray's march is bound by its instruction count (several
// hundred per ray, the same for a ray repeated as for rays in turn); here
// one instruction serves every lane.
FlatPartCrossingLanes marchOverFlatPartLanes(const SurfaceAtlas& atlas, const FlatPartRayLanes& ray,
                                             const FlatPartBoundsLanes& bounds, LaneMask active);

}  // namespace hullmap
