// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "simulator/hull_structure.h"

namespace hullmap {

// What service does to a hull's coating, in surface coordinates (x, s;
// hull_form.h), laid out by seeded noise and seeded cells:
// - wear through the antifouling to the grey primer, and in the middle of
//   the worst patches to rusted bare steel; the edges of weld beads, where
//   paint is thinnest, wear first;
// - scratches (fenders, tugs, cleaning brushes) 0.4 to 1.2 mm wide and 3 to
//   20 cm long, running roughly along the ship: most only into the
//   antifouling, showing it brighter where its weathered skin is gone, some
//   down to the primer;
// - blistering in patches: domes 2 to 6 mm across and up to 0.5 mm high
//   (relief, so part of the ground-truth surface), a few burst with rust
//   in them;
// - rust streaks below the welds, where the coating fails first: stains 5
//   to 35 cm long that run down from a seam weld, or down beside a butt
//   weld, 4 mm wide at their source and fading as they widen to 1 to 2.5 cm.
// Deterministic for a seed.
class PaintDamage {
 public:
  // The highest a blister stands above the paint.
  static constexpr double kHighestBlisterM = 0.0005;

  PaintDamage(std::uint64_t seed, const HullStructure& structure) : seed_(seed), structure_(structure) {}

  struct Sample {
    Eigen::Vector3d colour;
    double height_m = 0;  // blisters' relief above the paint
  };
  // The coating at (x, s), given the colour the intact paint has there.
  Sample apply(double x, double s, const Eigen::Vector3d& paint) const;

 private:
  std::uint64_t key(std::uint64_t layer) const;
  // How deep wear has gone: 0 intact, 1 to the primer, 2 to the steel.
  int wearDepth(double x, double s) const;
  // A scratch's cover of the point (0 to 1, its edges spread over a grid
  // cell of the surface atlas, so that fine lines do not alias) and whether
  // it reaches the primer.
  struct Scratch {
    double cover = 0;
    bool to_primer = false;
  };
  Scratch scratch(double x, double s) const;
  struct Blister {
    double height_m = 0, swelling = 0;  // swelling: 0 at its rim, 1 at its top
    bool burst = false;
  };
  Blister blister(double x, double s) const;
  // The rust stain's opacity, 0 to 1.
  double rustStain(double x, double s) const;

  std::uint64_t seed_;
  HullStructure structure_;
};

}  // namespace hullmap
