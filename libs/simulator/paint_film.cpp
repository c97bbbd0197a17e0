// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/paint_film.h"

#include <algorithm>
#include <cmath>

#include "simulator/procedural_noise.h"

namespace hullmap {
namespace {

// A roller 9 inches (23 cm) wide, the common size for large flat work.
constexpr double kRollerWidthM = 0.23;

// A tongue of wet paint that slid down: half width a across it, reaching
// `length` below its top at its middle (an elliptical lower edge), its film
// thickening down from nothing at the top to `film` and ending in a rounded
// lip of `lip` a few millimetres inside the edge, where the paint gathered.
// (dx, ds): the point from the tongue's top centre, ds down the section.
double tongueThickness(double dx, double ds, double a, double length, double film, double lip) {
  if (ds <= 0 || std::abs(dx) >= a) return 0;
  const double across = 1 - (dx / a) * (dx / a);
  const double edge = length * std::sqrt(across);
  if (ds >= edge) return 0;
  const double lip_width = std::min(0.003, 0.5 * edge);
  const double to_edge = edge - ds;
  const double lip_offset = (to_edge - lip_width) / lip_width;
  const double lip_shape = std::abs(lip_offset) < 1 ? std::sqrt(1 - lip_offset * lip_offset) : 0;
  const double sheet = film * std::sqrt(ds / edge) * std::min(1.0, to_edge / lip_width);
  return std::sqrt(across) * (sheet + lip * lip_shape);
}

}  // namespace

std::uint64_t PaintFilm::key(std::uint64_t layer) const { return mix64(seed_ * 131 + layer); }

double PaintFilm::shade(double x, double s) const {
  // Roller stipple: value noise at 0.9 and 2.5 mm, about 1 % standard
  // deviation together (value noise spreads about 0.2 round its mean).
  const double stipple =
      0.04 * (valueNoise(x, s, 0.0009, key(1)) - 0.5) + 0.03 * (valueNoise(x, s, 0.0025, key(2)) - 0.5);
  // The laps: each stroke's strip along x a little thicker or thinner (up
  // to 1.5 %), the change spread over the 1 cm where strokes overlap.
  const double strip = x / kRollerWidthM;
  const double strip_index = std::floor(strip), within = (strip - strip_index) * kRollerWidthM;
  auto lap = [&](double index) { return 0.03 * (latticeValue(static_cast<std::int64_t>(index), 0, key(3)) - 0.5); };
  const double overlap = std::clamp(within / 0.01, 0.0, 1.0);
  const double laps = overlap * lap(strip_index) + (1 - overlap) * lap(strip_index - 1);
  // Weathering and uneven film build over 4 cm and 30 cm.
  const double weathering =
      0.03 * (valueNoise(x, s, 0.04, key(4)) - 0.5) + 0.03 * (valueNoise(x, s, 0.3, key(5)) - 0.5);
  return 1 + stipple + laps + weathering;
}

double PaintFilm::excessThickness(double x, double s) const {
  // Each run and sag lies wholly inside a cell of its own kind, so that a
  // point looks at one cell per kind. Typical film excesses of a few
  // tenths of a dry coat (antifouling is applied at about 100 to 150
  // micrometres per coat): assumed values.
  struct Kind {
    double cell_x, cell_s, chance;
    double half_width_min, half_width_max, length_min, length_max, film, lip;
    std::uint64_t layer;
  };
  constexpr Kind kRuns{0.25, 0.3, 0.2, 0.002, 0.005, 0.03, 0.12, 0.00012, 0.0002, 10};
  constexpr Kind kSags{0.8, 0.6, 0.12, 0.05, 0.15, 0.015, 0.04, 0.00008, 0.00012, 20};
  double thickest = 0;
  for (const Kind& kind : {kRuns, kSags}) {
    const auto i = static_cast<std::int64_t>(std::floor(x / kind.cell_x));
    const auto j = static_cast<std::int64_t>(std::floor(s / kind.cell_s));
    const CellDraws draw{i, j, key(kind.layer)};
    if (draw(0) >= kind.chance) continue;
    const double a = kind.half_width_min + (kind.half_width_max - kind.half_width_min) * draw(1);
    const double length = kind.length_min + (kind.length_max - kind.length_min) * draw(2);
    const double top_x = i * kind.cell_x + a + (kind.cell_x - 2 * a) * draw(3);
    const double top_s = j * kind.cell_s + (kind.cell_s - length) * draw(4);
    const double film = kind.film * (0.5 + 0.5 * draw(5)), lip = kind.lip * (0.5 + 0.5 * draw(6));
    thickest = std::max(thickest, tongueThickness(x - top_x, s - top_s, a, length, film, lip));
  }
  return thickest;
}

}  // namespace hullmap
