// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/hull_form.h"

#include <cmath>
#include <sstream>

namespace hullmap {
namespace {

// The centre of the bilge turn in the section (y, z).
Eigen::Vector2d bilgeCentre(const HullForm& hull) {
  return {hull.half_beam_m - hull.bilge_radius_m, -hull.draft_m + hull.bilge_radius_m};
}

}  // namespace

std::string HullForm::problem() const {
  std::ostringstream out;
  if (!(std::isfinite(length_m) && length_m > 0)) out << "length_m must be positive";
  else if (!(std::isfinite(half_beam_m) && half_beam_m > 0)) out << "half_beam_m must be positive";
  else if (!(std::isfinite(draft_m) && draft_m > 0)) out << "draft_m must be positive";
  else if (!(std::isfinite(bilge_radius_m) && bilge_radius_m > 0 && bilge_radius_m <= draft_m &&
             bilge_radius_m <= half_beam_m)) {
    out << "bilge_radius_m must be positive and fit the draft and the half beam";
  }
  return out.str();
}

Eigen::Vector3d HullForm::pointAt(double x, double s) const {
  if (s <= sideLength()) return {x, half_beam_m, -s};
  if (s <= sideLength() + bilgeLength()) {
    const double angle = (s - sideLength()) / bilge_radius_m;  // 0 at the side, pi/2 at the bottom
    const Eigen::Vector2d centre = bilgeCentre(*this);
    return {x, centre.x() + bilge_radius_m * std::cos(angle), centre.y() - bilge_radius_m * std::sin(angle)};
  }
  return {x, half_beam_m - bilge_radius_m - (s - sideLength() - bilgeLength()), -draft_m};
}

Eigen::Vector3d HullForm::normalAt(double s) const {
  if (s <= sideLength()) return Eigen::Vector3d::UnitY();
  if (s <= sideLength() + bilgeLength()) {
    const double angle = (s - sideLength()) / bilge_radius_m;
    return {0, std::cos(angle), -std::sin(angle)};
  }
  return -Eigen::Vector3d::UnitZ();
}

Eigen::Vector3d HullForm::sectionTangentAt(double s) const {
  if (s <= sideLength()) return -Eigen::Vector3d::UnitZ();
  if (s <= sideLength() + bilgeLength()) {
    const double angle = (s - sideLength()) / bilge_radius_m;
    return {0, -std::sin(angle), -std::cos(angle)};
  }
  return -Eigen::Vector3d::UnitY();
}

HullForm HullForm::offsetBy(double height_m) const {
  return HullForm{length_m, half_beam_m + height_m, draft_m + height_m, bilge_radius_m + height_m};
}

SurfaceLocation locateOnHull(const HullForm& hull, const Eigen::Vector3d& point) {
  // The section splits into the side (above the bilge centre), the bottom
  // (inboard of it) and the bilge quadrant between; each part's nearest
  // surface point is straightforward.
  const Eigen::Vector2d centre = bilgeCentre(hull);
  const double y = point.y(), z = point.z();
  if (z >= centre.y()) return {point.x(), -z, y - hull.half_beam_m};
  if (y <= centre.x()) {
    return {point.x(), hull.sideLength() + hull.bilgeLength() + (centre.x() - y), -hull.draft_m - z};
  }
  const double dy = y - centre.x(), dz = z - centre.y();
  return {point.x(), hull.sideLength() + hull.bilge_radius_m * std::atan2(-dz, dy),
          std::hypot(dy, dz) - hull.bilge_radius_m};
}

std::optional<HullHit> intersectHull(const HullForm& hull, const Eigen::Vector3d& origin,
                                     const Eigen::Vector3d& direction) {
  const double beam = hull.half_beam_m, draft = hull.draft_m, radius = hull.bilge_radius_m;
  const Eigen::Vector2d centre = bilgeCentre(hull);
  // The nearest candidate so far, with its outward normal; its s is worked
  // out once at the end, since on the bilge that takes an arctangent.
  enum class Part { kSide, kBottom, kBilge };
  struct Candidate {
    double distance;
    Part part;
    Eigen::Vector3d normal;
  };
  std::optional<Candidate> best;
  auto consider = [&](double distance, Part part, const Eigen::Vector3d& normal) {
    if (!(distance > 1e-12) || (best && distance >= best->distance)) return;
    const double x = origin.x() + distance * direction.x();
    if (x < 0 || x > hull.length_m) return;
    if (normal.dot(direction) >= 0) return;  // meets the surface from inside
    best = Candidate{distance, part, normal};
  };
  // The side, y = half_beam, for -(draft - radius) <= z <= 0.
  if (direction.y() != 0) {
    const double distance = (beam - origin.y()) / direction.y();
    const double z = origin.z() + distance * direction.z();
    if (z <= 0 && z >= centre.y()) consider(distance, Part::kSide, Eigen::Vector3d::UnitY());
  }
  // The bottom, z = -draft, for 0 <= y <= half_beam - radius.
  if (direction.z() != 0) {
    const double distance = (-draft - origin.z()) / direction.z();
    const double y = origin.y() + distance * direction.y();
    if (y >= 0 && y <= centre.x()) consider(distance, Part::kBottom, -Eigen::Vector3d::UnitZ());
  }
  // The bilge: the cylinder about the x axis through the centre, in its outer
  // lower quadrant (y >= centre y, z <= centre z). In the (y, z) plane:
  // |o + t d - c|^2 = r^2 with d the ray's (y, z) part (not unit).
  const Eigen::Vector2d d(direction.y(), direction.z());
  const Eigen::Vector2d o = Eigen::Vector2d(origin.y(), origin.z()) - centre;
  const double a = d.squaredNorm();
  if (a > 0) {
    const double b = o.dot(d), c = o.squaredNorm() - radius * radius;
    const double discriminant = b * b - a * c;
    if (discriminant >= 0) {
      const double root = std::sqrt(discriminant);
      // The two roots, written so that neither loses digits to cancellation.
      const double q = -(b + std::copysign(root, b));
      for (double distance : {q / a, c / q}) {
        if (!std::isfinite(distance)) continue;
        const Eigen::Vector2d offset = o + distance * d;
        if (offset.x() < 0 || offset.y() > 0) continue;  // another quadrant of the cylinder
        consider(distance, Part::kBilge, Eigen::Vector3d(0, offset.x() / radius, offset.y() / radius));
      }
    }
  }
  if (!best) return std::nullopt;
  const Eigen::Vector3d point = origin + best->distance * direction;
  double s = 0;
  switch (best->part) {
    case Part::kSide:
      s = -point.z();
      break;
    case Part::kBottom:
      s = hull.sideLength() + hull.bilgeLength() + (centre.x() - point.y());
      break;
    case Part::kBilge:
      s = hull.sideLength() + radius * std::atan2(-(point.z() - centre.y()), point.y() - centre.x());
      break;
  }
  return HullHit{best->distance, point, best->normal, point.x(), s};
}

HullHitLanes intersectHullLanes(const HullForm& hull, const LaneVector3& origin, const LaneVector3& direction) {
  // intersectHull's candidates, lane by lane, in the same order.
  const double beam = hull.half_beam_m, draft = hull.draft_m, radius = hull.bilge_radius_m;
  const Eigen::Vector2d centre = bilgeCentre(hull);
  Lanes best = broadcast(INFINITY);
  LaneMask found{}, on_bilge{};
  // Where a candidate `hits` (facing the ray: normal . direction < 0), keep
  // it if it is the nearest so far.
  auto consider = [&](Lanes distance, LaneMask hits, Lanes facing, bool bilge) {
    const Lanes x = origin.x + distance * direction.x;
    hits &= (distance > 1e-12) & (distance < best) & (x >= 0) & (x <= hull.length_m) & (facing < 0);
    best = hits ? distance : best;
    found |= hits;
    on_bilge = hits ? maskOf(bilge) : on_bilge;
  };
  {  // the side
    const Lanes distance = (beam - origin.y) / direction.y;
    const Lanes z = origin.z + distance * direction.z;
    consider(distance, (direction.y != 0) & (z <= 0) & (z >= centre.y()), direction.y, false);
  }
  {  // the bottom
    const Lanes distance = (-draft - origin.z) / direction.z;
    const Lanes y = origin.y + distance * direction.y;
    consider(distance, (direction.z != 0) & (y >= 0) & (y <= centre.x()), -direction.z, false);
  }
  // The bilge quadrant.
  const Lanes oy = origin.y - centre.x(), oz = origin.z - centre.y();
  const Lanes a = direction.y * direction.y + direction.z * direction.z;
  const Lanes b = oy * direction.y + oz * direction.z, c = oy * oy + oz * oz - radius * radius;
  const Lanes discriminant = b * b - a * c;
  const Lanes root = sqrtLanes(lanesMax(discriminant, broadcast(0)));
  const Lanes q = -(b + eachLane(root, b, [](double r, double sign) { return std::copysign(r, sign); }));
  for (const Lanes distance : {q / a, c / q}) {
    const Lanes offset_y = oy + distance * direction.y, offset_z = oz + distance * direction.z;
    const Lanes facing = offset_y / radius * direction.y + offset_z / radius * direction.z;
    consider(distance, (a > 0) & (discriminant >= 0) & (distance - distance == 0) & (offset_y >= 0) & (offset_z <= 0),
             facing, true);
  }
  return {found, on_bilge, best};
}

}  // namespace hullmap
