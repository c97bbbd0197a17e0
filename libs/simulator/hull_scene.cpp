// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/hull_scene.h"

#include <algorithm>
#include <cmath>

#include "simulator/flat_relief_march.h"

namespace hullmap {
namespace {

// Where along a ray, and where on the hull.
struct RayPoint {
  double t;
  SurfaceLocation location;
  double above_relief;  // the ray's height above the relief there: negative once it has passed into it
};

// The rates at which a ray's surface coordinates change along it, at a
// point: d(x, s, height)/dt, with their reciprocals (the march divides by
// them at every step; infinite for a zero rate).
struct SurfaceRates {
  double x, s, height;
  double inverse_x, inverse_s, inverse_height, inverse_x_minus_s;
};
SurfaceRates ratesAlong(const HullForm& hull, const SurfaceLocation& location, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d normal = hull.normalAt(location.s), tangent = hull.sectionTangentAt(location.s);
  double s_rate = tangent.dot(direction);
  // On the bilge, arc length at the ray's height is longer than on the
  // moulded surface by (R + h) / R.
  if (location.s > hull.sideLength() && location.s < hull.sideLength() + hull.bilgeLength()) {
    s_rate *= hull.bilge_radius_m / (hull.bilge_radius_m + location.height);
  }
  const double height_rate = normal.dot(direction);
  return {direction.x(), s_rate, height_rate, 1 / direction.x(), 1 / s_rate, 1 / height_rate, 1 / (direction.x() - s_rate)};
}

// Where the rates hold along a whole stretch of the ray: on the flat side
// and bottom; on the bilge they change from point to point.
enum class SectionPart { kSide, kBilge, kBottom };
SectionPart sectionPart(const HullForm& hull, double s) {
  if (s <= hull.sideLength()) return SectionPart::kSide;
  return s < hull.sideLength() + hull.bilgeLength() ? SectionPart::kBilge : SectionPart::kBottom;
}

// The parameter at which a point moving from `from` at `rate` leaves [low, high].
double timeToLeave(double from, double rate, double inverse_rate, double low, double high) {
  if (rate > 0) return (high - from) * inverse_rate;
  if (rate < 0) return (low - from) * inverse_rate;
  return INFINITY;
}

// The parameter at which a coordinate w (in grid cells) moving at `rate`
// metres of surface per unit of the parameter next reaches an integer.
double timeToNextInteger(double w, double rate, double inverse_rate) {
  if (rate > 0) return (std::floor(w) + 1 - w) * SurfaceAtlas::kSpacingM * inverse_rate;
  if (rate < 0) return (std::ceil(w) - 1 - w) * SurfaceAtlas::kSpacingM * inverse_rate;
  return INFINITY;
}

// The parameter at which the ray next crosses an edge of the atlas'
// triangles: a grid line u = i or v = j, or a cell's diagonal u - v = k, in
// grid units (u, v) = (x, s) / spacing. Between two crossings the relief
// under the ray is one plane, so the ray's height above it is linear there.
double timeToNextEdge(const SurfaceLocation& location, const SurfaceRates& rates) {
  constexpr double kCellsPerMetre = 1 / SurfaceAtlas::kSpacingM;
  const double u = location.x * kCellsPerMetre, v = location.s * kCellsPerMetre;
  return std::min({timeToNextInteger(u, rates.x, rates.inverse_x), timeToNextInteger(v, rates.s, rates.inverse_s),
                   timeToNextInteger(u - v, rates.x - rates.s, rates.inverse_x_minus_s)});
}

constexpr double kMaxPathInReliefM = 0.5;  // grazing rays give up after this much relief

}  // namespace

HullScene::HullScene(const HullForm& hull, const HullAppearance& appearance)
    : hull_(hull),
      appearance_(appearance),
      atlas_(appearance, hull.length_m, hull.sectionLength()),
      relief_top_(hull.offsetBy(appearance.highestRelief() + 1e-4)),
      relief_bottom_(hull.offsetBy(appearance.lowestRelief() - 1e-4)) {
  if (appearance.structure().bilge_keel) bilge_keel_.emplace(hull, *appearance.structure().bilge_keel);
}

std::optional<SurfaceSample> HullScene::intersect(const Eigen::Vector3d& origin,
                                                  const Eigen::Vector3d& direction) const {
  std::optional<SurfaceSample> relief = intersectRelief(origin, direction);
  if (!bilge_keel_) return relief;
  std::optional<SurfaceSample> keel = intersectBilgeKeel(origin, direction);
  if (keel && (!relief || keel->distance < relief->distance)) return keel;
  return relief;
}

void HullScene::prepareFor(const std::vector<ProbeRay>& probes) const {
  // A ray reads the relief between the surfaces above and below it, which
  // lie a few millimetres apart: the tiles where it crosses the two hold
  // all it reads but for the rare ray that crosses a tile's edge between.
  std::vector<Eigen::Vector2d> crossings;
  crossings.reserve(2 * probes.size());
  for (const ProbeRay& probe : probes) {
    for (const HullForm* surface : {&relief_top_, &relief_bottom_}) {
      if (const std::optional<HullHit> hit = intersectHull(*surface, probe.origin, probe.direction)) {
        crossings.emplace_back(hit->x, hit->s);
      }
    }
  }
  atlas_.prepareTilesAt(crossings);
}

std::optional<SurfaceSample> HullScene::intersectBilgeKeel(const Eigen::Vector3d& origin,
                                                           const Eigen::Vector3d& direction) const {
  const std::optional<KeelHit> hit = bilge_keel_->intersect(origin, direction);
  if (!hit) return std::nullopt;
  // Painted and fouled like the hull, as if the bar's faces were unrolled
  // from its root: the paint and fouling of (x, root s + up + across).
  const double s = bilge_keel_->rootS() + hit->up + hit->across;
  SurfaceSample sample;
  sample.distance = hit->distance;
  sample.point = origin + hit->distance * direction;
  sample.normal = hit->normal;
  sample.albedo = appearance_.detailAt(hit->x, s).albedo;
  return sample;
}

std::optional<double> HullScene::marchOverRelief(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                                 double t, double give_up) const {
  auto at = [&](double t) -> std::optional<RayPoint> {
    const SurfaceLocation location = locateOnHull(hull_, origin + t * direction);
    if (!atlas_.covers(location.x, location.s)) return std::nullopt;  // off the ends or out of the water
    return RayPoint{t, location, location.height - atlas_.height(location.x, location.s)};
  };
  const double highest = appearance_.highestRelief() + 1e-4, lowest = appearance_.lowestRelief() - 1e-4;
  // March from one edge of the relief's triangles to the next, so that no
  // crossing is missed however steep the relief, except above a block
  // whose highest relief the ray clears: that block is skipped until the
  // ray leaves it or sinks to its top, without reading the relief. The
  // surface coordinates are taken afresh at every step, since on the bilge
  // they are not linear along the ray.
  //
  // The last point known to lie above the relief (its height there if read).
  RayPoint above{t, locateOnHull(hull_, origin + t * direction), NAN};
  std::optional<RayPoint> inside;
  SurfaceRates rates{};
  std::optional<SectionPart> rates_part;  // where `rates` were taken
  while (!inside) {
    const SurfaceLocation here = locateOnHull(hull_, origin + t * direction);
    if (!atlas_.covers(here.x, here.s)) return std::nullopt;  // off the ends or out of the water
    const SectionPart part = sectionPart(hull_, here.s);
    if (part != rates_part || part == SectionPart::kBilge) {
      rates = ratesAlong(hull_, here, direction);
      rates_part = part;
    }
    auto edgeStep = [&] { return timeToNextEdge(here, rates) * (1 + 1e-9) + 1e-12; };
    double step;
    const SurfaceAtlas::Block block = atlas_.blockBelow(here.x, here.s, here.height);
    if (here.height > block.highest_m) {
      if (rates.height >= 0 && here.height > highest) return std::nullopt;  // rising out of the relief
      double leave = std::min(timeToLeave(here.x, rates.x, rates.inverse_x, block.x0, block.x1),
                              timeToLeave(here.s, rates.s, rates.inverse_s, block.s0, block.s1));
      // On the bilge the rates change as the ray sinks (by far less than
      // this margin over a block): stop short of the edge rather than past it.
      // There, at least to the next edge of the triangles, which stays in
      // the block or leaves it; elsewhere at least a nanometre, so that a
      // ray that sank to the block's top passes below it.
      leave = part == SectionPart::kBilge ? 0.95 * leave : leave + 1e-9;
      const double sink = rates.height < 0 ? (block.highest_m - here.height) * rates.inverse_height : INFINITY;
      step = std::max(part == SectionPart::kBilge ? edgeStep() : 1e-9, std::min(leave, sink));
      above = RayPoint{t, here, NAN};
    } else {
      const RayPoint point{t, here, here.height - atlas_.height(here.x, here.s)};
      if (point.above_relief <= 0) {
        inside = point;
        break;
      }
      above = point;
      step = edgeStep();
    }
    // Never past the bottom of the relief: a ray along the normal crosses
    // no edge at all, and must still land inside.
    if (rates.height < 0) step = std::min(step, (lowest - here.height) * rates.inverse_height);
    t += step;
    if (t > give_up) return std::nullopt;
  }
  if (std::isnan(above.above_relief)) above.above_relief = above.location.height - atlas_.height(above.location.x, above.location.s);
  // The crossing lies between `above` and `inside`: regula falsi with the
  // Illinois modification, exact in one step where the relief is one plane
  // between them.
  RayPoint below = *inside;
  double weight_above = 1, weight_below = 1;
  RayPoint hit = below;
  for (int iteration = 0; iteration < 30; ++iteration) {
    const double fa = weight_above * above.above_relief, fb = weight_below * below.above_relief;
    const double t = above.t + (below.t - above.t) * fa / (fa - fb);
    const std::optional<RayPoint> probe = at(t);
    if (!probe) break;
    hit = *probe;
    // 1e-8 m: far below what any ground truth is judged at.
    if (std::abs(probe->above_relief) < 1e-8 || below.t - above.t < 1e-8) break;
    if (probe->above_relief > 0) {
      above = *probe;
      weight_above = 1;
      weight_below *= 0.5;
    } else {
      below = *probe;
      weight_below = 1;
      weight_above *= 0.5;
    }
  }
  return hit.t;
}

std::optional<SurfaceSample> HullScene::intersectRelief(const Eigen::Vector3d& origin,
                                                        const Eigen::Vector3d& direction) const {
  const std::optional<HullHit> entry = intersectHull(relief_top_, origin, direction);
  if (!entry) return std::nullopt;
  const double give_up = entry->distance + kMaxPathInReliefM;
  double t = entry->distance;
  // Where the ray meets the relief: its parameter, surface coordinates and the atlas there.
  std::optional<double> hit;
  SurfaceLocation location;
  SurfaceAtlas::Sample surface;
  const SurfaceLocation start = locateOnHull(hull_, origin + t * direction);
  const SectionPart start_part = sectionPart(hull_, start.s);
  if (start_part != SectionPart::kBilge) {
    // The side and the bottom, where most rays land, have their own fast
    // and exact march; a ray that passes onto the bilge goes on below.
    constexpr double kCellsPerMetre = 1 / SurfaceAtlas::kSpacingM;
    const SurfaceRates rates = ratesAlong(hull_, start, direction);
    const FlatPartRay ray{start.x * kCellsPerMetre, start.s * kCellsPerMetre, start.height,
                          rates.x * kCellsPerMetre, rates.s * kCellsPerMetre, rates.height};
    const bool side = start_part == SectionPart::kSide;
    FlatPartBounds bounds;
    bounds.v_low = side ? 0 : (hull_.sideLength() + hull_.bilgeLength()) * kCellsPerMetre;
    bounds.v_high = side ? hull_.sideLength() * kCellsPerMetre : INFINITY;
    bounds.u_end = hull_.length_m * kCellsPerMetre;
    bounds.v_end = hull_.sectionLength() * kCellsPerMetre;
    bounds.highest_m = appearance_.highestRelief() + 1e-4;
    bounds.lowest_m = appearance_.lowestRelief() - 1e-4;
    bounds.give_up = give_up - t;
    const FlatPartCrossing crossing = marchOverFlatPart(atlas_, ray, bounds);
    if (crossing.outcome == FlatPartCrossing::Outcome::kMiss) return std::nullopt;
    if (crossing.outcome == FlatPartCrossing::Outcome::kHit) {
      hit = t + crossing.t;
      location = SurfaceLocation{crossing.x, crossing.s, crossing.surface.relief.height_m};
      surface = crossing.surface;
    }
    t += crossing.t;
  }
  if (!hit) {
    hit = marchOverRelief(origin, direction, t, give_up);
    if (!hit) return std::nullopt;
    location = locateOnHull(hull_, origin + *hit * direction);
    surface = atlas_.sample(location.x, location.s, true);
  }
  return reliefSample(origin, direction, *hit, location.s, surface);
}

SurfaceSample HullScene::reliefSample(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t,
                                      double s, const SurfaceAtlas::Sample& surface) const {
  const SurfaceAtlas::HeightSample& relief = surface.relief;
  // The normal of a height field h(x, s) over a surface with unit tangents
  // e_x, e_s and normal n: n - h_x e_x - h_s e_s, normalised.
  const Eigen::Vector3d normal =
      (hull_.normalAt(s) - relief.slope_x * Eigen::Vector3d::UnitX() - relief.slope_s * hull_.sectionTangentAt(s))
          .normalized();
  SurfaceSample sample;
  sample.distance = t;
  sample.point = origin + t * direction;
  sample.normal = normal.dot(direction) <= 0 ? normal : -normal;
  sample.albedo = surface.albedo;
  return sample;
}

Scene::LaneHits HullScene::intersectLanes(const LaneVector3& origin, const LaneVector3& direction,
                                          LaneMask active) const {
  // intersectRelief's steps, lane by lane.
  LaneMask one_by_one = bilge_keel_ ? active & bilge_keel_->mayHit(origin, direction) : LaneMask{};
  const HullHitLanes entry = intersectHullLanes(relief_top_, origin, direction);
  LaneMask lanes = active & ~one_by_one & entry.found;
  one_by_one |= lanes & entry.on_bilge;
  lanes &= ~entry.on_bilge;
  // Where each ray enters the relief, on the side or the bottom (locateOnHull).
  const Lanes t = entry.distance;
  const LaneVector3 start = origin + direction * t;
  const double bilge_centre_y = hull_.half_beam_m - hull_.bilge_radius_m;
  const double bilge_centre_z = -hull_.draft_m + hull_.bilge_radius_m;
  const LaneMask side = start.z >= bilge_centre_z;
  one_by_one |= lanes & ~side & (start.y > bilge_centre_y);  // on the bilge after all
  lanes &= side | (start.y <= bilge_centre_y);
  const double bottom_s = hull_.sideLength() + hull_.bilgeLength();
  constexpr double kCellsPerMetre = 1 / SurfaceAtlas::kSpacingM;
  FlatPartRayLanes ray;
  ray.u = start.x * kCellsPerMetre;
  ray.v = (side ? -start.z : bottom_s + (bilge_centre_y - start.y)) * kCellsPerMetre;
  ray.height = side ? start.y - hull_.half_beam_m : -hull_.draft_m - start.z;
  // ratesAlong on the flat parts: the side's normal is y and its section
  // tangent -z, the bottom's -z and -y.
  ray.u_rate = direction.x * kCellsPerMetre;
  ray.v_rate = (side ? -direction.z : -direction.y) * kCellsPerMetre;
  ray.height_rate = side ? direction.y : -direction.z;
  FlatPartBoundsLanes bounds;
  bounds.v_low = side ? Lanes{} : broadcast(bottom_s * kCellsPerMetre);
  bounds.v_high = side ? broadcast(hull_.sideLength() * kCellsPerMetre) : broadcast(INFINITY);
  bounds.u_end = hull_.length_m * kCellsPerMetre;
  bounds.v_end = hull_.sectionLength() * kCellsPerMetre;
  bounds.highest_m = appearance_.highestRelief() + 1e-4;
  bounds.lowest_m = appearance_.lowestRelief() - 1e-4;
  bounds.give_up = (t + kMaxPathInReliefM) - t;
  const FlatPartCrossingLanes crossing = marchOverFlatPartLanes(atlas_, ray, bounds, lanes);
  one_by_one |= crossing.left_part;  // on into the bilge's relief

  // reliefSample, lane by lane, where the crossing lies on a flat part
  // (not always so: the last triangle may reach a little past its edge).
  LaneHits hits{};
  const LaneMask on_side = crossing.s <= hull_.sideLength(), on_bottom = crossing.s > bottom_s;
  hits.hit = crossing.hit & (on_side | on_bottom);
  hits.distance = t + crossing.t;
  hits.point = origin + direction * hits.distance;
  // The side's normal is y and its section tangent -z, the bottom's -z and -y.
  const LaneVector3 normal{-crossing.slope_x, on_side ? broadcast(1) : crossing.slope_s,
                           on_side ? crossing.slope_s : broadcast(-1)};
  const Lanes length = sqrtLanes(normal.dot(normal));
  const LaneVector3 unit{normal.x / length, normal.y / length, normal.z / length};
  const LaneMask facing = unit.dot(direction) <= 0;
  hits.normal = {facing ? unit.x : -unit.x, facing ? unit.y : -unit.y, facing ? unit.z : -unit.z};
  hits.albedo = crossing.albedo;
  const LaneMask finish_alone = one_by_one | (crossing.hit & ~hits.hit);
  if (!any(finish_alone)) return hits;
  for (int k = 0; k < kLanes; ++k) {
    if (!finish_alone[k]) continue;
    const Eigen::Vector3d lane_origin(origin.x[k], origin.y[k], origin.z[k]);
    const Eigen::Vector3d lane_direction(direction.x[k], direction.y[k], direction.z[k]);
    if (one_by_one[k]) {
      writeLane(k, intersect(lane_origin, lane_direction), hits);
      continue;
    }
    SurfaceAtlas::Sample surface;
    surface.relief.slope_x = crossing.slope_x[k];
    surface.relief.slope_s = crossing.slope_s[k];
    for (int c = 0; c < 3; ++c) surface.albedo[c] = static_cast<float>(crossing.albedo[c][k]);
    writeLane(k, reliefSample(lane_origin, lane_direction, hits.distance[k], crossing.s[k], surface), hits);
  }
  return hits;
}

}  // namespace hullmap
