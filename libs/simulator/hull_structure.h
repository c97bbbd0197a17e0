// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>

namespace hullmap {

// A bilge keel: a flat bar welded along the middle of the bilge turn,
// standing out along the hull's normal there, that damps the ship's roll.
// Its root sits a little inside the hull, where the weld hides it.
struct BilgeKeel {
  double x_start_m = 8, x_end_m = 22;
  double height_m = 0.3, thickness_m = 0.015;
};

// A sea chest: a recess in the shell plating behind a grating, through
// which the engines draw cooling water. Niche areas like it foul far more
// than the open hull (Moser et al. 2017), so a hull inspection must find and
// judge them. A rectangle in surface coordinates, with bars running down
// the section at a fixed pitch and a frame round the edge, both flush with
// the hull, and the recess floor `recess_m` behind them.
struct SeaChest {
  double x_start_m = 10.9, x_end_m = 11.5;
  double s_start_m = 2.75, s_end_m = 3.15;
  double recess_m = 0.04;
  double frame_width_m = 0.03;
  double bar_pitch_m = 0.05, bar_width_m = 0.012;

  bool contains(double x, double s) const { return x >= x_start_m && x < x_end_m && s >= s_start_m && s < s_end_m; }
};

// The steelwork of the hull in surface coordinates (x along the ship, s down
// the section; hull_form.h): plates joined by butt welds across the ship
// and seam welds along it, each a raised bead, and optionally a sea chest
// and a bilge keel.
struct HullStructure {
  double butt_offset_m = 1.2, butt_spacing_m = 2.4;  // butt welds at x = offset + k spacing
  double seam_spacing_m = 2.6;                       // seam welds at s = k spacing, k >= 1
  double weld_half_width_m = 0.004, weld_height_m = 0.0015;
  std::optional<SeaChest> sea_chest;
  std::optional<BilgeKeel> bilge_keel;

  // The distance, in the surface, from (x, s) to the nearest weld's centre line.
  double weldDistance(double x, double s) const;
  // The height of the steel above the moulded hull surface: weld beads
  // (an elliptic profile) positive, the sea chest's recess negative.
  double steelHeight(double x, double s) const;
  bool inSeaChest(double x, double s) const { return sea_chest && sea_chest->contains(x, s); }
  // On the floor of the sea chest's recess, not on its bars or frame.
  bool inSeaChestRecess(double x, double s) const;
};

}  // namespace hullmap
