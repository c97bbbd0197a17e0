// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/hull_appearance.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "simulator/procedural_noise.h"

namespace hullmap {
namespace {

constexpr int kRegionSamples = 40;  // per side of a region, for its cover

}  // namespace

SurfaceDetail HullAppearance::detailAt(double x, double s) const {
  // Red antifouling paint with its faint texture and its runs and sags.
  const double excess = film_.excessThickness(x, s);
  // Where the film is thicker it is a little deeper in colour, by up to 4 %.
  Eigen::Vector3d colour =
      Eigen::Vector3d(0.42, 0.10, 0.07) * film_.shade(x, s) * (1 - 0.04 * excess / PaintFilm::kThickestExcessM);
  double height = structure_.steelHeight(x, s) + excess;
  if (condition_ == HullCondition::kInService) {
    const PaintDamage::Sample damaged = damage_.apply(x, s, colour);
    colour = damaged.colour;
    height += damaged.height_m;
    // Grime gathers along the weld beads and in the sea chest's recess.
    if (structure_.weldDistance(x, s) < structure_.weld_half_width_m) colour *= 0.7;
    if (structure_.inSeaChestRecess(x, s)) colour *= 0.35;
  }
  // A brownish-green slime film over it.
  const double film = 0.7 * fouling_.slime(x, s);
  colour = (1 - film) * colour + film * Eigen::Vector3d(0.20, 0.22, 0.10);
  if (const std::optional<Organism> organism = fouling_.macrofouling(x, s)) {
    colour = organism->colour;
    height += organism->height_m;
  }
  return SurfaceDetail{colour.cwiseMin(1.0).cast<float>(), static_cast<float>(height)};
}

// Barnacles reach 0.55 x 6 mm, tube worms 1.6 x 1.3 mm, algae 1.5 mm, on
// top of a weld bead, a run of paint and a blister at most.
double HullAppearance::highestRelief() const {
  return structure_.weld_height_m + PaintFilm::kThickestExcessM + PaintDamage::kHighestBlisterM + 0.0034;
}
double HullAppearance::lowestRelief() const { return structure_.sea_chest ? -structure_.sea_chest->recess_m : 0.0; }

int HullAppearance::regionAt(double x, double s) const {
  if (structure_.inSeaChest(x, s)) return kSeaChestRegion;
  return 1 + 100 * static_cast<int>(std::floor(x)) + static_cast<int>(std::floor(s));
}

std::string HullAppearance::regionName(int region) const {
  if (region == kSeaChestRegion) return "sea chest";
  std::ostringstream name;
  const Bounds b = regionBounds(region);
  name << "x " << b.x0 << "-" << b.x1 << " m, s " << b.s0 << "-" << b.s1 << " m";
  return name.str();
}

HullAppearance::Bounds HullAppearance::regionBounds(int region) const {
  if (region == kSeaChestRegion && structure_.sea_chest) {
    const SeaChest& chest = *structure_.sea_chest;
    return {chest.x_start_m, chest.x_end_m, chest.s_start_m, chest.s_end_m};
  }
  const double x0 = (region - 1) / 100, s0 = (region - 1) % 100;
  return {x0, x0 + 1, s0, s0 + 1};
}

double HullAppearance::macrofoulingCover(int region) const {
  const Bounds b = regionBounds(region);
  int inside = 0, covered = 0;
  for (int i = 0; i < kRegionSamples; ++i) {
    for (int j = 0; j < kRegionSamples; ++j) {
      const double x = b.x0 + (i + 0.5) * (b.x1 - b.x0) / kRegionSamples;
      const double s = b.s0 + (j + 0.5) * (b.s1 - b.s0) / kRegionSamples;
      if (regionAt(x, s) != region) continue;  // the sea chest cut out of a square
      ++inside;
      covered += fouling_.macrofouling(x, s).has_value();
    }
  }
  return inside == 0 ? 0.0 : 100.0 * covered / inside;
}

int HullAppearance::levelOfFouling(int region) const {
  // Below 1 % cover the scale has no macrofouling rank: such a region
  // counts by its slime, as 1 or 0.
  const double cover = macrofoulingCover(region);
  if (cover > 40) return 5;
  if (cover > 15) return 4;
  if (cover > 5) return 3;
  if (cover >= 1) return 2;
  const Bounds b = regionBounds(region);
  double film = 0;
  for (int i = 0; i < kRegionSamples; ++i) {
    for (int j = 0; j < kRegionSamples; ++j) {
      film += fouling_.slime(b.x0 + (i + 0.5) * (b.x1 - b.x0) / kRegionSamples,
                             b.s0 + (j + 0.5) * (b.s1 - b.s0) / kRegionSamples);
    }
  }
  return film / (kRegionSamples * kRegionSamples) > 0.05 ? 1 : 0;
}

}  // namespace hullmap
