// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "simulator/hull_form.h"

namespace hullmap {

// A niche area of the hull (sea chest, grating, thruster tunnel, ...): a
// rectangle in the hull's surface coordinates, x along the ship and s down
// the section from the waterline, metres. Inspection guidance reports
// these apart from the open hull.
struct NicheArea {
  std::string name;
  double x_start_m = 0, x_end_m = 0, s_start_m = 0, s_end_m = 0;

  bool contains(double x, double s) const { return x >= x_start_m && x < x_end_m && s >= s_start_m && s < s_end_m; }
};

// What the coverage report knows of the ship: its section (simulator/
// hull_form.h: a vertical side, a bilge turn and a flat bottom, in a frame
// with x along the ship, z up and the waterline at z = 0) and its niche
// areas.
struct HullDescription {
  HullForm form;
  std::vector<NicheArea> niche_areas;
};

// Reads a hull file: the simulator's ground_truth/hull.json
// ("hullmap-simulated-hull/1", whose sea chest becomes a niche area) or
// one written by hand ("hullmap-hull/1": length_m, half_beam_m, draft_m,
// bilge_radius_m, and optional niche_areas [{name, x_m: [from, to], s_m:
// [from, to]}]). InputError naming the file and the field otherwise.
HullDescription readHullDescription(const std::string& path);

}  // namespace hullmap
