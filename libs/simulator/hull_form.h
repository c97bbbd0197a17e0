// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>

#include "core/lanes.h"

namespace hullmap {

// The parametric midship section of a ship's hull, swept along its length:
// the surface the dive simulator's camera surveys. World frame: x along the
// ship (0 to length), y across it from the centreline towards the surveyed
// side, z up with the waterline at z = 0. The section is a vertical side
// y = half_beam from the waterline down, a bilge turn (a quarter circle of
// bilge_radius), and a flat bottom z = -draft in to the centreline.
//
// Points on the surface are addressed by (x, s), s the arc length along the
// section from the waterline (s = 0) down the side, round the bilge and
// along the bottom: a coordinate that texture, plate seams and fouling
// regions are laid out in.
struct HullForm {
  double length_m = 30;
  double half_beam_m = 6;
  double draft_m = 5;
  double bilge_radius_m = 1.5;

  // Empty when the dimensions make a hull; otherwise what is wrong.
  std::string problem() const;

  double sideLength() const { return draft_m - bilge_radius_m; }        // s where the bilge starts
  double bilgeLength() const { return 0.5 * M_PI * bilge_radius_m; }
  double sectionLength() const { return sideLength() + bilgeLength() + half_beam_m - bilge_radius_m; }

  // The surface point at (x, s) and its unit normal, pointing out into the water.
  Eigen::Vector3d pointAt(double x, double s) const;
  Eigen::Vector3d normalAt(double s) const;
  // The unit tangent of the section at s, pointing towards increasing s.
  Eigen::Vector3d sectionTangentAt(double s) const;

  // The surface `height_m` out along the normal (inwards if negative): the
  // same kind of section, with the same bilge centre.
  HullForm offsetBy(double height_m) const;
};

// A point near the hull in surface coordinates: (x, s) of the nearest point
// of the moulded surface, and the height above it along its normal.
struct SurfaceLocation {
  double x = 0, s = 0, height = 0;
};
SurfaceLocation locateOnHull(const HullForm& hull, const Eigen::Vector3d& point);

struct HullHit {
  double distance = 0;        // along the ray's unit direction
  Eigen::Vector3d point;      // world frame
  Eigen::Vector3d normal;     // outward unit normal
  double x = 0, s = 0;        // surface coordinates
};

// The first point where a ray from outside the hull meets its surface
// (exactly: two planes and a cylinder), or nullopt if it misses the hull or
// starts inside it. `direction` must be a unit vector.
std::optional<HullHit> intersectHull(const HullForm& hull, const Eigen::Vector3d& origin,
                                     const Eigen::Vector3d& direction);

// intersectHull for rays side by side (core/lanes.h): the lanes with a hit,
// its distance, and whether it is on the bilge rather than a flat part.
struct HullHitLanes {
  LaneMask found, on_bilge;
  Lanes distance;
};
HullHitLanes intersectHullLanes(const HullForm& hull, const LaneVector3& origin, const LaneVector3& direction);

}  // namespace hullmap
