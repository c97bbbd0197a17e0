// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/bilge_keel.h"

#include <cmath>

namespace hullmap {

BilgeKeelGeometry::BilgeKeelGeometry(const HullForm& hull, const BilgeKeel& keel)
    : keel_(keel),
      root_s_(hull.sideLength() + 0.5 * hull.bilgeLength()),
      root_(hull.pointAt(0, root_s_)),
      up_(hull.normalAt(root_s_)),
      across_(hull.sectionTangentAt(root_s_)),
      // Where the bar's sides leave the curved hull, half a thickness off
      // its centre line, the hull has fallen away by the sagitta: reach in
      // past it so that no gap shows.
      embedded_m_(0.01 + keel.thickness_m * keel.thickness_m / (8 * hull.bilge_radius_m)) {}

std::optional<KeelHit> BilgeKeelGeometry::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const {
  // The slab method in the bar's own frame: the ray is inside the box
  // between the latest entry into and the earliest exit from the three slabs.
  const Eigen::Vector3d offset = origin - root_;
  const std::array<Eigen::Vector3d, 3> axes = {Eigen::Vector3d::UnitX(), up_, across_};
  const std::array<double, 3> low = {keel_.x_start_m, -embedded_m_, -0.5 * keel_.thickness_m};
  const std::array<double, 3> high = {keel_.x_end_m, keel_.height_m, 0.5 * keel_.thickness_m};
  double enter = -INFINITY, leave = INFINITY;
  int entry_axis = -1;
  double entry_sign = 0;
  for (int k = 0; k < 3; ++k) {
    const double position = axes[k].dot(offset), rate = axes[k].dot(direction);
    if (rate == 0) {
      if (position < low[k] || position > high[k]) return std::nullopt;
      continue;
    }
    double t_low = (low[k] - position) / rate, t_high = (high[k] - position) / rate;
    double sign = -1;  // entering through the low face: its outward normal points down the axis
    if (t_low > t_high) {
      std::swap(t_low, t_high);
      sign = 1;
    }
    if (t_low > enter) {
      enter = t_low;
      entry_axis = k;
      entry_sign = sign;
    }
    leave = std::min(leave, t_high);
  }
  if (!(enter <= leave) || !(enter > 0) || entry_axis < 0) return std::nullopt;
  const Eigen::Vector3d on_bar = offset + enter * direction;
  return KeelHit{enter, entry_sign * axes[entry_axis], on_bar.x(), up_.dot(on_bar), across_.dot(on_bar)};
}

LaneMask BilgeKeelGeometry::mayHit(const LaneVector3& origin, const LaneVector3& direction) const {
  // The slab method, as in intersect(), on the box grown by a margin that
  // covers any difference in rounding between the two.
  constexpr double kMarginM = 1e-6;
  const LaneVector3 offset = origin - LaneVector3{broadcast(root_.x()), broadcast(root_.y()), broadcast(root_.z())};
  const std::array<Eigen::Vector3d, 3> axes = {Eigen::Vector3d::UnitX(), up_, across_};
  const std::array<double, 3> low = {keel_.x_start_m, -embedded_m_, -0.5 * keel_.thickness_m};
  const std::array<double, 3> high = {keel_.x_end_m, keel_.height_m, 0.5 * keel_.thickness_m};
  Lanes enter = broadcast(-INFINITY), leave = broadcast(INFINITY);
  for (int k = 0; k < 3; ++k) {
    const LaneVector3 axis{broadcast(axes[k].x()), broadcast(axes[k].y()), broadcast(axes[k].z())};
    const Lanes position = axis.dot(offset), rate = axis.dot(direction);
    const Lanes t_low = (low[k] - kMarginM - position) / rate, t_high = (high[k] + kMarginM - position) / rate;
    // A ray parallel to the slab is inside it throughout, or never.
    const LaneMask parallel = rate == 0;
    const LaneMask inside = (position >= low[k] - kMarginM) & (position <= high[k] + kMarginM);
    const Lanes nearer = parallel ? broadcast(-INFINITY) : lanesMin(t_low, t_high);
    const Lanes farther = parallel ? (inside ? broadcast(INFINITY) : broadcast(-INFINITY)) : lanesMax(t_low, t_high);
    enter = lanesMax(enter, nearer);
    leave = lanesMin(leave, farther);
  }
  return (enter <= leave) & (leave > 0);
}

std::array<Eigen::Vector3d, 8> BilgeKeelGeometry::corners() const {
  std::array<Eigen::Vector3d, 8> corners;
  for (int k = 0; k < 8; ++k) {
    const double x = k & 1 ? keel_.x_end_m : keel_.x_start_m;
    const double across = (k & 2 ? 0.5 : -0.5) * keel_.thickness_m;
    const double up = k & 4 ? keel_.height_m : -embedded_m_;
    corners[k] = root_ + x * Eigen::Vector3d::UnitX() + up * up_ + across * across_;
  }
  return corners;
}

}  // namespace hullmap
