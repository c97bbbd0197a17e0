// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/fouling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "simulator/procedural_noise.h"

namespace hullmap {
namespace {

std::optional<Organism> taller(const std::optional<Organism>& a, const std::optional<Organism>& b) {
  if (!a) return b;
  if (!b) return a;
  return a->height_m >= b->height_m ? a : b;
}

}  // namespace

Fouling::Fouling(std::uint64_t seed, const HullStructure& structure, HullCondition condition)
    : seed_(seed), structure_(structure), fouled_(condition == HullCondition::kInService) {
  // Everything density() depends on: the seed and the sea chest.
  identity_ = mix64(seed);
  if (const std::optional<SeaChest>& chest = structure.sea_chest) {
    for (double bound : {chest->x_start_m, chest->x_end_m, chest->s_start_m, chest->s_end_m}) {
      std::uint64_t bits;
      std::memcpy(&bits, &bound, sizeof bits);
      identity_ = mix64(identity_ ^ bits);
    }
  }
}

std::uint64_t Fouling::key(std::uint64_t layer) const { return mix64(seed_ * 31 + layer); }

double Fouling::cellDensity(std::int64_t i, std::int64_t j, std::uint64_t layer, double x, double s) const {
  // The surface atlas asks about every point of a cell's neighbourhood in
  // turn, so a small cache per thread saves nearly every evaluation. It is
  // keyed by what the density depends on (identity_), as several fouling
  // layouts may be in use at once.
  struct Entry {
    std::uint64_t identity, layer;
    std::int64_t i, j;
    double density;
    bool filled;
  };
  constexpr size_t kEntries = 512;
  thread_local std::array<Entry, kEntries> cache{};
  Entry& entry = cache[mix64(static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(j) ^ layer) % kEntries];
  if (!entry.filled || entry.identity != identity_ || entry.layer != layer || entry.i != i || entry.j != j) {
    entry = Entry{identity_, layer, i, j, density(x, s), true};
  }
  return entry.density;
}

template <typename Visit>
void Fouling::forSettledCells(double x, double s, double cell_m, std::uint64_t k, double settle_fraction,
                              Visit visit) const {
  const auto ci = static_cast<std::int64_t>(std::floor(x / cell_m));
  const auto cj = static_cast<std::int64_t>(std::floor(s / cell_m));
  // The cells round (ci, cj) where an organism settled, and where. The
  // surface atlas asks about its points row by row, a few dozen in a row
  // in each cell: the last neighbourhood of each layer is kept per thread,
  // so that the hashes are worked out once per cell, not once per point.
  struct Settled {
    std::int64_t i, j;
    double cx, cs;
  };
  struct Neighbourhood {
    std::uint64_t identity, layer;
    std::int64_t ci, cj;
    double cell_m, settle_fraction;
    int count;
    Settled cells[9];
    bool filled;
  };
  thread_local std::array<Neighbourhood, 4> kept{};
  Neighbourhood& here = kept[k % kept.size()];
  if (!here.filled || here.identity != identity_ || here.layer != k || here.ci != ci || here.cj != cj ||
      here.cell_m != cell_m || here.settle_fraction != settle_fraction) {
    here = Neighbourhood{identity_, k, ci, cj, cell_m, settle_fraction, 0, {}, true};
    for (std::int64_t i = ci - 1; i <= ci + 1; ++i) {
      for (std::int64_t j = cj - 1; j <= cj + 1; ++j) {
        // Whether an organism settled in a cell depends on the cell, not on
        // the point asked about, so that none is cut where density changes.
        const double cx = (i + latticeValue(i, j, k + 1)) * cell_m, cs = (j + latticeValue(i, j, k + 2)) * cell_m;
        if (latticeValue(i, j, k) <= settle_fraction * std::pow(cellDensity(i, j, k, cx, cs), 2)) {
          here.cells[here.count++] = {i, j, cx, cs};
        }
      }
    }
  }
  for (int n = 0; n < here.count; ++n) visit(here.cells[n].i, here.cells[n].j, here.cells[n].cx, here.cells[n].cs);
}

double Fouling::density(double x, double s) const {
  const double open_hull = valueNoise(x, s, 1.7, key(3));
  if (!structure_.sea_chest) return open_hull;
  // The niche's extra settlement fades out over 5 cm round it, so that no
  // patch of fouling ends in a cut at its edge.
  const SeaChest& chest = *structure_.sea_chest;
  const double outside = std::hypot(std::max({chest.x_start_m - x, 0.0, x - chest.x_end_m}),
                                    std::max({chest.s_start_m - s, 0.0, s - chest.s_end_m}));
  return std::min(1.0, open_hull + 0.6 * std::max(0.0, 1 - outside / 0.05));
}

double Fouling::slime(double x, double s) const {
  if (!fouled_) return 0;
  const double n = 0.6 * valueNoise(x, s, 0.35, key(1)) + 0.4 * valueNoise(x, s, 0.08, key(2));
  const double cover = std::clamp((n - 0.35) * 2.5, 0.0, 1.0);
  if (cover == 0) return 0;
  // Thicker and thinner streaks 3 cm wide, four times as long along the
  // ship (the flow's direction), and millimetre-scale clumping.
  const double thickness =
      0.55 + 0.35 * valueNoise(0.25 * x, s, 0.03, key(14)) + 0.1 * valueNoise(x, s, 0.004, key(15));
  return cover * thickness;
}

std::optional<Organism> Fouling::barnacle(double x, double s) const {
  constexpr double kCellM = 0.014;
  const std::uint64_t k = key(6);
  std::optional<Organism> found;
  forSettledCells(x, s, kCellM, k, 0.55, [&](std::int64_t i, std::int64_t j, double cx, double cs) {
    const double radius = 0.0025 + 0.0035 * latticeValue(i, j, k + 3);
    const double r = std::hypot(x - cx, s - cs) / radius;
    if (r >= 1) return;
    // A volcano: the wall plates rise from the rim (r = 1) to the orifice
    // (r = 0.3), whose opercular plates sit lower and darker.
    const double height = 0.55 * radius;
    Organism shell;
    if (r < 0.3) {
      shell.height_m = 0.55 * height;
      shell.colour = Eigen::Vector3d(0.28, 0.25, 0.22);
    } else {
      const double wall = (r - 0.3) / 0.7;
      shell.height_m = height * std::sqrt(1 - wall * wall);
      const double ridges = 0.5 + 0.5 * std::cos(12 * std::atan2(s - cs, x - cx));
      shell.colour = Eigen::Vector3d(0.78, 0.74, 0.66) * (0.8 + 0.25 * ridges);
    }
    found = taller(found, shell);
  });
  return found;
}

std::optional<Organism> Fouling::tubeWorm(double x, double s) const {
  constexpr double kCellM = 0.04;
  const std::uint64_t k = key(12);
  std::optional<Organism> found;
  forSettledCells(x, s, kCellM, k, 0.45, [&](std::int64_t i, std::int64_t j, double cx, double cs) {
    const double arc_radius = 0.006 + 0.009 * latticeValue(i, j, k + 3);
    const double start = 2 * M_PI * latticeValue(i, j, k + 4);
    const double sweep = 1 + 2.5 * latticeValue(i, j, k + 5);
    const double tube_radius = 0.0008 + 0.0005 * latticeValue(i, j, k + 6);
    // The distance to the arc: radial where the point's angle lies within
    // the sweep, otherwise to the nearer end of the tube.
    const double angle = std::atan2(s - cs, x - cx);
    const double within = std::remainder(angle - start - 0.5 * sweep, 2 * M_PI);
    double distance;
    if (std::abs(within) <= 0.5 * sweep) {
      distance = std::abs(std::hypot(x - cx, s - cs) - arc_radius);
    } else {
      const double end = within > 0 ? start + sweep : start;
      distance = std::hypot(x - cx - arc_radius * std::cos(end), s - cs - arc_radius * std::sin(end));
    }
    if (distance >= tube_radius) return;
    const double across = distance / tube_radius;
    found = taller(found, Organism{tube_radius * 1.6 * std::sqrt(1 - across * across),
                                   Eigen::Vector3d(0.86, 0.84, 0.79) * (0.85 + 0.15 * across)});
  });
  return found;
}

std::optional<Organism> Fouling::algae(double x, double s) const {
  const double d = density(x, s);
  const double patch = valueNoise(x, s, 0.12, key(4)) + 0.25 * valueNoise(x, s, 0.02, key(5));
  const double threshold = 1.25 - 0.9 * d * d;
  if (patch <= threshold) return std::nullopt;
  const double tuft = valueNoise(x, s, 0.0015, key(11));
  // The turf thickens from the patch's edge inwards, up to about 1.5 mm.
  const double height = std::min(1.0, (patch - threshold) * 8) * (0.0006 + 0.0009 * tuft);
  return Organism{height, Eigen::Vector3d(0.10, 0.30, 0.08) * (0.8 + 0.4 * valueNoise(x, s, 0.004, key(13)))};
}

std::optional<Organism> Fouling::macrofouling(double x, double s) const {
  if (!fouled_) return std::nullopt;
  return taller(taller(barnacle(x, s), tubeWorm(x, s)), algae(x, s));
}

}  // namespace hullmap
