// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/hull_structure.h"

#include <algorithm>
#include <cmath>

namespace hullmap {

double HullStructure::weldDistance(double x, double s) const {
  const double butt = x - butt_offset_m;
  const double to_butt = std::abs(butt - butt_spacing_m * std::round(butt / butt_spacing_m));
  const double nearest_seam = std::max(1.0, std::round(s / seam_spacing_m)) * seam_spacing_m;
  return std::min(to_butt, std::abs(s - nearest_seam));
}

bool HullStructure::inSeaChestRecess(double x, double s) const {
  if (!inSeaChest(x, s)) return false;
  const SeaChest& chest = *sea_chest;
  const double frame = chest.frame_width_m;
  if (x < chest.x_start_m + frame || x >= chest.x_end_m - frame || s < chest.s_start_m + frame ||
      s >= chest.s_end_m - frame) {
    return false;
  }
  const double along = x - chest.x_start_m - frame;
  const double in_pitch = along - chest.bar_pitch_m * std::floor(along / chest.bar_pitch_m);
  return in_pitch >= chest.bar_width_m;
}

double HullStructure::steelHeight(double x, double s) const {
  if (inSeaChest(x, s)) return inSeaChestRecess(x, s) ? -sea_chest->recess_m : 0.0;
  const double offset = weldDistance(x, s) / weld_half_width_m;
  return offset < 1 ? weld_height_m * std::sqrt(1 - offset * offset) : 0.0;
}

}  // namespace hullmap
