// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "core/lanes.h"
#include "simulator/hull_form.h"
#include "simulator/hull_structure.h"

namespace hullmap {

// Where a ray meets the bilge keel: its distance, the face's outward
// normal, and where on the bar (x along the ship, `up` from its root
// along the hull normal, `across` its thickness).
struct KeelHit {
  double distance = 0;
  Eigen::Vector3d normal;
  double x = 0, up = 0, across = 0;
};

// A bilge keel (hull_structure.h) as the box it is, at the middle of the
// hull's bilge turn: x along the ship, the bilge's normal there up the bar,
// the section's tangent across it.
class BilgeKeelGeometry {
 public:
  BilgeKeelGeometry(const HullForm& hull, const BilgeKeel& keel);

  // The surface coordinate of the keel's root.
  double rootS() const { return root_s_; }
  std::optional<KeelHit> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
  // The lanes (core/lanes.h) whose rays may meet the keel: all those that
  // intersect() finds a hit for, and a few that pass within a micrometre.
  LaneMask mayHit(const LaneVector3& origin, const LaneVector3& direction) const;
  // The eight corners: bit 0 the end (x start, x end), bit 1 the side
  // (-across, +across), bit 2 root or top.
  std::array<Eigen::Vector3d, 8> corners() const;

 private:
  BilgeKeel keel_;
  double root_s_;
  Eigen::Vector3d root_, up_, across_;  // root_ on the hull at x = 0
  double embedded_m_;                    // how far the box reaches inside the hull
};

}  // namespace hullmap
