// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "simulator/fouling.h"
#include "simulator/hull_condition.h"
#include "simulator/hull_structure.h"
#include "simulator/paint_damage.h"
#include "simulator/paint_film.h"

namespace hullmap {

// The hull's surface at one point: what it looks like and how far it
// stands off the moulded hull surface (weld beads and fouling up, the sea
// chest's recess down), metres along the outward normal.
struct SurfaceDetail {
  Eigen::Vector3f albedo;  // diffuse reflectance per channel (red, green, blue), 0 to 1
  float height_m = 0;
};

// The region of the hull that a Level of Fouling is judged over: the sea
// chest is one region, the open hull is cut into 1 m x 1 m squares.
constexpr int kSeaChestRegion = 0;

// What the hull looks like at surface coordinates (x, s) (hull_form.h): the
// steelwork (hull_structure.h) in antifouling paint as it was applied
// (paint_film.h), in service worn, scratched, blistered and stained
// (paint_damage.h) and under a slime film and macrofouling (fouling.h),
// with its relief. Deterministic for a seed.
class HullAppearance {
 public:
  HullAppearance(std::uint64_t seed, HullStructure structure, HullCondition condition = HullCondition::kInService)
      : structure_(structure),
        condition_(condition),
        film_(seed),
        damage_(seed, structure),
        fouling_(seed, structure, condition) {}

  SurfaceDetail detailAt(double x, double s) const;
  // The greatest height detailAt can give, and the lowest.
  double highestRelief() const;
  double lowestRelief() const;

  const HullStructure& structure() const { return structure_; }
  HullCondition condition() const { return condition_; }

  // The region holding (x, s): kSeaChestRegion, or 1 + 100 floor(x) + floor(s)
  // for the open hull's square at (floor(x), floor(s)) metres.
  int regionAt(double x, double s) const;
  std::string regionName(int region) const;
  // The percentage of a region's area under macrofouling, sampled on a
  // 40 x 40 grid, and the ground-truth Level of Fouling it gives (Floerl et
  // al. 2005: 0 none, 1 slime only, 2 1-5 % macrofouling cover, 3 6-15 %,
  // 4 16-40 %, 5 41-100 %).
  double macrofoulingCover(int region) const;
  int levelOfFouling(int region) const;

 private:
  struct Bounds {
    double x0, x1, s0, s1;
  };
  Bounds regionBounds(int region) const;

  HullStructure structure_;
  HullCondition condition_;
  PaintFilm film_;
  PaintDamage damage_;
  Fouling fouling_;
};

}  // namespace hullmap
