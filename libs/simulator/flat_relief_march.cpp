// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/flat_relief_march.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

namespace hullmap {
namespace {

// floor() for the coordinates of a march, without a call into the maths library.
std::int64_t floorToInteger(double w) {
  const auto truncated = static_cast<std::int64_t>(w);
  return truncated - (static_cast<double>(truncated) > w);
}

// The ray's crossings of one family of parallel edges (w = integer, for w
// one of u, v and u - v): the next one's parameter, the parameter between
// two, and which way the integer part of w steps there.
struct EdgeCrossings {
  double next_t, interval;
  int step;

  void advance() { next_t += interval; }
};
EdgeCrossings edgeCrossings(double w, double rate, double inverse_rate, double t) {
  const double cell = static_cast<double>(floorToInteger(w));
  if (rate > 0) return {t + (cell + 1 - w) * inverse_rate, inverse_rate, 1};
  if (rate < 0) return {t + (cell - w) * inverse_rate, -inverse_rate, -1};
  return {INFINITY, INFINITY, 0};
}

// The parameter, from now, at which a coordinate at `from` moving at `rate`
// leaves [low, high].
double timeToLeave(double from, double rate, double inverse_rate, double low, double high) {
  if (rate > 0) return (high - from) * inverse_rate;
  if (rate < 0) return (low - from) * inverse_rate;
  return INFINITY;
}

constexpr std::int64_t kTileCells = SurfaceAtlas::kTileCells;
constexpr bool isPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }
static_assert(isPowerOfTwo(SurfaceAtlas::kTileCells) && isPowerOfTwo(SurfaceAtlas::kCoarseBlockCells) &&
              isPowerOfTwo(SurfaceAtlas::kFineBlockCells));

}  // namespace

FlatPartCrossing marchOverFlatPart(const SurfaceAtlas& atlas, const FlatPartRay& ray, const FlatPartBounds& bounds) {
  using Outcome = FlatPartCrossing::Outcome;
  auto uAt = [&](double t) { return ray.u + t * ray.u_rate; };
  auto vAt = [&](double t) { return ray.v + t * ray.v_rate; };
  auto heightAt = [&](double t) { return ray.height + t * ray.height_rate; };
  const double diagonal_rate = ray.u_rate - ray.v_rate;
  // Divisions are dear and the march needs these at every step.
  const double inverse_u_rate = 1 / ray.u_rate, inverse_v_rate = 1 / ray.v_rate;
  const double inverse_diagonal_rate = 1 / diagonal_rate, inverse_height_rate = 1 / ray.height_rate;
  // Below the lowest relief the ray is inside it wherever it is.
  const double bottom_t = ray.height_rate < 0 ? (bounds.lowest_m - ray.height) * inverse_height_rate : INFINITY;
  std::int64_t tile_i = -1, tile_j = -1;
  SurfaceAtlas::TileView view{};
  // Where the ray is at t, or why the march ends there.
  struct Position {
    double u, v, height;
    std::int64_t i, j;  // the cell
    int a, b;           // the cell within its tile
  };
  auto positionAt = [&](double t, std::int64_t i, std::int64_t j) -> std::optional<Position> {
    const double u = uAt(t), v = vAt(t);
    if (!(u >= 0 && u < bounds.u_end && v >= 0 && v < bounds.v_end && i >= 0 && j >= 0)) return std::nullopt;
    if (i / kTileCells != tile_i || j / kTileCells != tile_j) {
      tile_i = i / kTileCells;
      tile_j = j / kTileCells;
      view = atlas.tileView(tile_i, tile_j);
    }
    return Position{u, v, heightAt(t), i, j, static_cast<int>(i - tile_i * kTileCells),
                    static_cast<int>(j - tile_j * kTileCells)};
  };
  // How far the ray may go from `here` without reading the relief: while it
  // is above the highest relief of a block round it (the tile, or a coarse
  // or a fine block), until it leaves that block (a nanometre past its
  // edge, so that the march resumes in the next) or sinks to its top; the
  // furthest such step, or none.
  auto safeStep = [&](const Position& here) {
    double step = 0;
    auto consider = [&](float top, std::int64_t cells) {
      if (!(here.height > top)) return false;
      // The block's first cell (blocks are a power of two cells wide).
      const double i0 = static_cast<double>(here.i & ~(cells - 1)), j0 = static_cast<double>(here.j & ~(cells - 1));
      const double leave = std::min(timeToLeave(here.u, ray.u_rate, inverse_u_rate, i0, i0 + cells),
                                    timeToLeave(here.v, ray.v_rate, inverse_v_rate, j0, j0 + cells)) + 1e-9;
      const double sink = ray.height_rate < 0 ? (top - here.height) * inverse_height_rate : INFINITY;
      step = std::max({step, std::min(leave, sink), 1e-9});
      return true;
    };
    // Each level is asked: a fine block may be cleared where its coarse
    // block is not, and a larger block cleared gives a longer step.
    consider(view.highest, kTileCells);
    consider(view.coarseHighest(here.a, here.b), SurfaceAtlas::kCoarseBlockCells);
    consider(view.fineHighest(here.a, here.b), SurfaceAtlas::kFineBlockCells);
    return step;
  };
  double t = 0;
  for (;;) {
    if (t > bounds.give_up) return {Outcome::kMiss, t};
    const double u = uAt(t), v = vAt(t);
    std::int64_t i = floorToInteger(u), j = floorToInteger(v);
    std::optional<Position> here = positionAt(t, i, j);
    if (!here) return {Outcome::kMiss, t};  // off the ends or out of the water
    if (v < bounds.v_low || v > bounds.v_high) return {Outcome::kLeftPart, t};
    if (ray.height_rate >= 0 && here->height > bounds.highest_m) return {Outcome::kMiss, t};  // rising out of the relief
    if (const double step = safeStep(*here); step > 0) {
      t += step;
      continue;
    }
    // The ray is below the fine block's highest relief: walk it from one
    // edge of the triangles to the next, cell by cell, until it crosses the
    // relief or reaches a cell whose block it clears.
    std::int64_t diagonal = floorToInteger(u - v);
    EdgeCrossings along_u = edgeCrossings(u, ray.u_rate, inverse_u_rate, t);
    EdgeCrossings along_v = edgeCrossings(v, ray.v_rate, inverse_v_rate, t);
    EdgeCrossings across = edgeCrossings(u - v, diagonal_rate, inverse_diagonal_rate, t);
    for (;;) {  // cell by cell
      // The cell's two triangles: (0,0) (1,0) (1,1) below its diagonal and
      // (0,0) (0,1) (1,1) above it.
      const double h00 = view.height(here->a, here->b), h10 = view.height(here->a + 1, here->b);
      const double h01 = view.height(here->a, here->b + 1), h11 = view.height(here->a + 1, here->b + 1);
      for (;;) {  // triangle by triangle
        const bool lower_triangle = diagonal >= i - j;
        const double slope_u = lower_triangle ? h10 - h00 : h11 - h01;
        const double slope_v = lower_triangle ? h11 - h10 : h01 - h00;
        auto aboveRelief = [&](double at) {
          return heightAt(at) - (h00 + (uAt(at) - i) * slope_u + (vAt(at) - j) * slope_v);
        };
        const double end = std::min({along_u.next_t, along_v.next_t, across.next_t, bottom_t});
        if (!std::isfinite(end)) return {Outcome::kMiss, t};  // rising along the normal
        const double above_start = aboveRelief(t), above_end = aboveRelief(end);
        if (above_end <= 0) {
          // Both heights are linear in t over the triangle: one division.
          const double fraction = above_start <= 0 ? 0 : above_start / (above_start - above_end);
          const double hit = t + (end - t) * fraction, hit_u = uAt(hit), hit_v = vAt(hit);
          return {Outcome::kHit, hit, hit_u * SurfaceAtlas::kSpacingM, hit_v * SurfaceAtlas::kSpacingM,
                  view.sample(here->a, here->b, hit_u - i, hit_v - j, true)};
        }
        t = end;
        if (end != across.next_t) break;
        diagonal += across.step;
        across.advance();
      }
      if (t == along_u.next_t) {
        i += along_u.step;
        along_u.advance();
      } else {
        j += along_v.step;
        along_v.advance();
      }
      if (t > bounds.give_up) return {Outcome::kMiss, t};
      here = positionAt(t, i, j);
      if (!here) return {Outcome::kMiss, t};
      if (here->v < bounds.v_low || here->v > bounds.v_high) return {Outcome::kLeftPart, t};
      // A block the ray clears: skip it from here, where the cell is known
      // exactly (found afresh on the edge, rounding might give its neighbour).
      if (const double step = safeStep(*here); step > 0) {
        t += step;
        break;
      }
    }
  }
}

}  // namespace hullmap
