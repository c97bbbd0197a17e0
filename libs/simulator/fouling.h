// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>

#include "simulator/hull_condition.h"
#include "simulator/hull_structure.h"

namespace hullmap {

// A fouling organism where it covers a point of the hull: its height above
// the steel (raised geometry the stereo matcher must recover) and colour.
struct Organism {
  double height_m = 0;
  Eigen::Vector3d colour;
};

// Procedural biofouling in surface coordinates (x, s), laid out by seeded
// noise so that it clusters the way settlement does: a slime film of
// uneven thickness (streaked along the ship by the flow past it) everywhere
// it is dense enough, and three kinds of macrofouling, all as
// raised relief at sub-millimetre detail:
// - barnacles, volcano-shaped shells 5 to 12 mm across with a dark
//   orifice, at most one per 14 mm cell;
// - tube worms (serpulids), calcareous tubes about 2 mm thick laid in
//   arcs of 6 to 15 mm radius;
// - algae, patchy turf about a millimetre high.
// Niche areas (the sea chest) foul more densely. A freshly painted hull
// (HullCondition::kFreshlyPainted) has neither slime nor macrofouling.
// Deterministic for a seed.
class Fouling {
 public:
  Fouling(std::uint64_t seed, const HullStructure& structure, HullCondition condition);

  // How strongly the spot invites settlement, 0 to 1.
  double density(double x, double s) const;
  // How much the slime film hides the paint, 0 to 1 (no relief): where
  // it covers the hull, and how thick it is there.
  double slime(double x, double s) const;
  // The tallest organism covering the point, if any.
  std::optional<Organism> macrofouling(double x, double s) const;

 private:
  std::optional<Organism> barnacle(double x, double s) const;
  std::optional<Organism> tubeWorm(double x, double s) const;
  std::optional<Organism> algae(double x, double s) const;
  std::uint64_t key(std::uint64_t layer) const;
  // Visits the cells of an organism layer (key k, square cells of cell_m)
  // round (x, s), the one holding it and its eight neighbours, in which an
  // organism settled: one is drawn with probability settle_fraction times
  // the squared density. visit(i, j, cx, cs) gets the organism's centre.
  template <typename Visit>
  void forSettledCells(double x, double s, double cell_m, std::uint64_t k, double settle_fraction, Visit visit) const;
  // density() at the centre (x, s) of cell (i, j) of an organism layer.
  double cellDensity(std::int64_t i, std::int64_t j, std::uint64_t layer, double x, double s) const;
  std::uint64_t seed_;
  HullStructure structure_;
  bool fouled_;
  std::uint64_t identity_;  // a hash of what density() depends on
};

}  // namespace hullmap
