// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/paint_damage.h"

#include <algorithm>
#include <cmath>

#include "simulator/procedural_noise.h"
#include "simulator/surface_atlas.h"

namespace hullmap {
namespace {

const Eigen::Vector3d kPrimer(0.38, 0.38, 0.36);       // grey anticorrosive epoxy
const Eigen::Vector3d kRustedSteel(0.20, 0.11, 0.06);  // bare steel under a skin of rust
const Eigen::Vector3d kRust(0.45, 0.22, 0.08);         // orange-brown rust washed out over the paint

// A streak of rust running down from its source: (dx, below) the point from
// the source, `length` long, narrow at the source and widening to
// `width_m` half-width as it fades out.
double streak(double dx, double below, double length, double width_m, double strength) {
  if (below <= 0 || below >= length) return 0;
  const double t = below / length;
  const double half_width = 0.002 + width_m * t;
  const double across = dx / half_width;
  if (std::abs(across) >= 1) return 0;
  return strength * (1 - t) * (1 - across * across);
}

}  // namespace

std::uint64_t PaintDamage::key(std::uint64_t layer) const { return mix64(seed_ * 137 + layer); }

PaintDamage::Sample PaintDamage::apply(double x, double s, const Eigen::Vector3d& paint) const {
  Sample result{paint, 0};
  Eigen::Vector3d& colour = result.colour;
  const int wear = wearDepth(x, s);
  if (wear == 2) return {kRustedSteel, 0};
  if (wear == 1) colour = kPrimer;
  if (const Scratch cut = scratch(x, s); cut.cover > 0) {
    // Below the weathered skin the antifouling is about 10 % brighter.
    const Eigen::Vector3d exposed =
        cut.to_primer || wear == 1 ? Eigen::Vector3d(0.9 * kPrimer) : Eigen::Vector3d(1.1 * paint);
    colour = (1 - cut.cover) * colour + cut.cover * exposed;
  }
  if (wear == 0) {
    if (const Blister dome = blister(x, s); dome.height_m > 0) {
      result.height_m = dome.height_m;
      // The stretched film over a blister is a little paler; a burst one
      // shows rust.
      colour *= 1 + 0.05 * dome.swelling;
      if (dome.burst && dome.swelling > 0.6) colour = kRust;
    }
  }
  const double stain = rustStain(x, s);
  colour = (1 - stain) * colour + stain * kRust;
  return result;
}

int PaintDamage::wearDepth(double x, double s) const {
  // Slow noise peaks where the hull rubs (fenders, the quay) and on the
  // weld beads, whose edges hold the thinnest film.
  // The fine noise and the weld add at most 0.4: below 0.65 the slow
  // noise alone says the paint is intact, and the rest need not be worked out.
  double wear = valueNoise(x, s, 0.5, key(1));
  if (wear <= 0.65) return 0;
  wear += 0.3 * valueNoise(x, s, 0.05, key(2));
  if (structure_.weldDistance(x, s) < 1.5 * structure_.weld_half_width_m) wear += 0.1;
  if (wear > 1.17) return 2;
  return wear > 1.05 ? 1 : 0;
}

PaintDamage::Scratch PaintDamage::scratch(double x, double s) const {
  // Up to two scratches per cell, each wholly inside it.
  constexpr double kCellM = 0.3;
  const auto i = static_cast<std::int64_t>(std::floor(x / kCellM));
  const auto j = static_cast<std::int64_t>(std::floor(s / kCellM));
  Scratch found;
  for (std::uint64_t candidate = 0; candidate < 2; ++candidate) {
    const CellDraws draw{i, j, key(10 + 10 * candidate)};
    if (draw(0) >= 0.35) continue;
    const double length = 0.03 + 0.17 * draw(1);
    const double angle = 0.6 * (draw(2) - 0.5);  // within 17 degrees of the ship's length
    const double half_width = 0.0002 + 0.0004 * draw(3);
    const Eigen::Vector2d along(std::cos(angle), std::sin(angle));
    const double reach_x = 0.5 * length * std::abs(along.x()) + half_width;
    const double reach_s = 0.5 * length * std::abs(along.y()) + half_width;
    const Eigen::Vector2d centre(i * kCellM + reach_x + (kCellM - 2 * reach_x) * draw(4),
                                 j * kCellM + reach_s + (kCellM - 2 * reach_s) * draw(5));
    const Eigen::Vector2d offset = Eigen::Vector2d(x, s) - centre;
    const double t = std::clamp(offset.dot(along), -0.5 * length, 0.5 * length);
    const double distance = (offset - t * along).norm();
    constexpr double kGrid = SurfaceAtlas::kSpacingM;
    const double cover = std::clamp((half_width + 0.5 * kGrid - distance) / kGrid, 0.0, 1.0);
    if (cover > found.cover) found = Scratch{cover, draw(6) < 0.4};
  }
  return found;
}

PaintDamage::Blister PaintDamage::blister(double x, double s) const {
  // Patches where the coating lost adhesion (osmosis, cathodic
  // disbonding), blisters thickening towards their middle.
  // (The fine noise adds at most 0.35: below 0.65 there is no patch.)
  double patch = valueNoise(x, s, 0.25, key(30));
  if (patch <= 0.65) return {};
  patch += 0.35 * valueNoise(x, s, 0.04, key(31));
  if (patch <= 1.0) return {};
  constexpr double kCellM = 0.007;
  const auto i = static_cast<std::int64_t>(std::floor(x / kCellM));
  const auto j = static_cast<std::int64_t>(std::floor(s / kCellM));
  const CellDraws draw{i, j, key(32)};
  if (draw(0) >= 0.6 * std::min(1.0, 5 * (patch - 1.0))) return {};
  const double radius = 0.001 + 0.002 * draw(1);
  const double cx = i * kCellM + radius + (kCellM - 2 * radius) * draw(2);
  const double cs = j * kCellM + radius + (kCellM - 2 * radius) * draw(3);
  const double r = std::hypot(x - cx, s - cs) / radius;
  if (r >= 1) return {};
  const double swelling = (1 - r * r) * (1 - r * r);
  const bool burst = draw(4) < 0.15;
  const double height = radius * (0.08 + 0.08 * draw(5)) * swelling * (burst ? 0.4 : 1.0);
  return {height, swelling, burst};
}

double PaintDamage::rustStain(double x, double s) const {
  double stain = 0;
  // Below a seam weld (along the ship, at s = k spacing): sources every
  // 15 cm cell along it, at most one each.
  const double seam = std::floor(s / structure_.seam_spacing_m) * structure_.seam_spacing_m;
  if (seam >= structure_.seam_spacing_m) {
    constexpr double kCellM = 0.15;
    const auto i = static_cast<std::int64_t>(std::floor(x / kCellM));
    const CellDraws draw{i, static_cast<std::int64_t>(std::lround(seam * 1000)), key(40)};
    if (draw(0) < 0.3) {
      const double source_x = i * kCellM + 0.01 + (kCellM - 0.02) * draw(1);
      stain = streak(x - source_x, s - seam - structure_.weld_half_width_m, 0.05 + 0.3 * draw(2),
                     0.004 + 0.006 * draw(3), 0.3 + 0.3 * draw(4));
    }
  }
  // Beside a butt weld (across the ship): sources in 30 cm cells down it,
  // each on one side of the bead.
  const double spacing = structure_.butt_spacing_m;
  const double butt = structure_.butt_offset_m + spacing * std::round((x - structure_.butt_offset_m) / spacing);
  constexpr double kCellM = 0.3;
  const auto j = static_cast<std::int64_t>(std::floor(s / kCellM));
  const CellDraws draw{static_cast<std::int64_t>(std::lround(butt * 1000)), j, key(41)};
  if (draw(0) < 0.3) {
    const double length = 0.05 + 0.2 * draw(1), width = 0.004 + 0.006 * draw(2);
    const double side = draw(3) < 0.5 ? -1 : 1;
    const double source_x = butt + side * (structure_.weld_half_width_m + 0.001 + width);
    const double source_s = j * kCellM + (kCellM - length) * draw(4);
    stain = std::max(stain, streak(x - source_x, s - source_s, length, width, 0.3 + 0.3 * draw(5)));
  }
  return stain;
}

}  // namespace hullmap
