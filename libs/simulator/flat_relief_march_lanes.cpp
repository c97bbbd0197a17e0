// SPDX-License-Identifier: GPL-3.0-or-later
// marchOverFlatPart (flat_relief_march.cpp) for rays side by side. The
// single ray's march is read first: this file takes the same steps, lane by
// lane, with a mask in place of each branch.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "simulator/flat_relief_march.h"

namespace hullmap {
namespace {

// Each lane's crossings of one family of parallel edges, as EdgeCrossings.
struct EdgeCrossingLanes {
  Lanes next_t, interval, step;
};
EdgeCrossingLanes edgeCrossings(Lanes w, Lanes rate, Lanes inverse_rate, Lanes t) {
  const Lanes cell = floorLanes(w);
  const Lanes infinite = broadcast(INFINITY);
  const LaneMask rising = rate > 0, falling = rate < 0;
  EdgeCrossingLanes crossings;
  crossings.next_t = rising ? t + (cell + 1 - w) * inverse_rate : falling ? t + (cell - w) * inverse_rate : infinite;
  crossings.interval = rising ? inverse_rate : falling ? -inverse_rate : infinite;
  crossings.step = rising ? broadcast(1) : falling ? broadcast(-1) : Lanes{};
  return crossings;
}
void assignWhere(LaneMask lanes, const EdgeCrossingLanes& from, EdgeCrossingLanes& to) {
  to.next_t = lanes ? from.next_t : to.next_t;
  to.interval = lanes ? from.interval : to.interval;
  to.step = lanes ? from.step : to.step;
}
// Passes the next crossing in the lanes given.
void advanceWhere(LaneMask lanes, EdgeCrossingLanes& crossings) {
  crossings.next_t = lanes ? crossings.next_t + crossings.interval : crossings.next_t;
}

Lanes timeToLeave(Lanes from, Lanes rate, Lanes inverse_rate, Lanes low, Lanes high) {
  return rate > 0 ? (high - from) * inverse_rate : rate < 0 ? (low - from) * inverse_rate : broadcast(INFINITY);
}

constexpr double kTileCells = SurfaceAtlas::kTileCells;

}  // namespace

FlatPartCrossingLanes marchOverFlatPartLanes(const SurfaceAtlas& atlas, const FlatPartRayLanes& ray,
                                             const FlatPartBoundsLanes& bounds, LaneMask active) {
  auto uAt = [&](Lanes t) { return ray.u + t * ray.u_rate; };
  auto vAt = [&](Lanes t) { return ray.v + t * ray.v_rate; };
  auto heightAt = [&](Lanes t) { return ray.height + t * ray.height_rate; };
  const Lanes diagonal_rate = ray.u_rate - ray.v_rate;
  const Lanes inverse_u_rate = 1 / ray.u_rate, inverse_v_rate = 1 / ray.v_rate;
  const Lanes inverse_diagonal_rate = 1 / diagonal_rate, inverse_height_rate = 1 / ray.height_rate;
  const Lanes bottom_t =
      ray.height_rate < 0 ? (bounds.lowest_m - ray.height) * inverse_height_rate : broadcast(INFINITY);

  FlatPartCrossingLanes result{};
  LaneMask marching = active;  // the lanes not yet done
  LaneMask walking{};          // the lanes walking cell by cell, the others between blocks
  Lanes t{};
  // Each lane's cell (whole numbers), its tile (kTileCells wide) and the
  // cell within the tile; the tile's highest relief, and the addresses of
  // its heights, its blocks' highest relief and its albedo, for gathers.
  Lanes i{}, j{}, a{}, b{};
  Lanes tile_i = broadcast(-1), tile_j = broadcast(-1), tile_top{};
  LaneIntegers heights_at{}, blocks_at{}, albedo_at{};
  // The walking lanes' diagonal, edge crossings and cell corners' heights.
  Lanes diagonal{};
  EdgeCrossingLanes along_u{}, along_v{}, across{};
  Lanes h00{}, h10{}, h01{}, h11{};
  // Where in its last cell each lane crossed the relief.
  Lanes hit_fu{}, hit_fv{};

  auto addresses = [](LaneIntegers base, Lanes index) {
    return base + __builtin_convertvector(index, LaneIntegers) * static_cast<std::int64_t>(sizeof(float));
  };
  // positionAt: of `lanes`, those on the atlas at (u, v) in cell (i, j),
  // with their tiles at hand.
  auto onAtlas = [&](LaneMask lanes, Lanes u, Lanes v) __attribute__((always_inline)) {
    lanes &= (u >= 0) & (u < bounds.u_end) & (v >= 0) & (v < bounds.v_end) & (i >= 0) & (j >= 0);
    const Lanes in_tile_i = floorLanes(i * (1.0 / kTileCells)), in_tile_j = floorLanes(j * (1.0 / kTileCells));
    const LaneMask moved = lanes & ((in_tile_i != tile_i) | (in_tile_j != tile_j));
    if (any(moved)) {
      for (int k = 0; k < kLanes; ++k) {
        if (!moved[k]) continue;
        // Neighbouring rays mostly share a tile: look it up once.
        int same = 0;
        while (same < k && !(moved[same] && in_tile_i[same] == in_tile_i[k] && in_tile_j[same] == in_tile_j[k])) ++same;
        if (same < k) {
          heights_at[k] = heights_at[same];
          blocks_at[k] = blocks_at[same];
          albedo_at[k] = albedo_at[same];
          tile_top[k] = tile_top[same];
          continue;
        }
        const SurfaceAtlas::TileView view =
            atlas.tileView(static_cast<std::int64_t>(in_tile_i[k]), static_cast<std::int64_t>(in_tile_j[k]));
        heights_at[k] = reinterpret_cast<std::intptr_t>(view.heights);
        blocks_at[k] = reinterpret_cast<std::intptr_t>(view.block_highest);
        albedo_at[k] = reinterpret_cast<std::intptr_t>(view.albedo);
        tile_top[k] = view.highest;
      }
      tile_i = moved ? in_tile_i : tile_i;
      tile_j = moved ? in_tile_j : tile_j;
    }
    a = lanes ? i - tile_i * kTileCells : a;
    b = lanes ? j - tile_j * kTileCells : b;
    return lanes;
  };
  // safeStep, for `lanes` at (u, v, height); zero in the others.
  auto safeStep = [&](LaneMask lanes, Lanes u, Lanes v, Lanes height) __attribute__((always_inline)) {
    // TileView::fineHighest and coarseHighest, gathered together.
    constexpr double kFine = SurfaceAtlas::kFineBlockCells;
    const Lanes fine_block = floorLanes(b * (1 / kFine)) * (kTileCells / kFine) + floorLanes(a * (1 / kFine));
    Lanes fine_top, coarse_top;
    gatherFloatPairs(addresses(blocks_at, 2 * fine_block), lanes, fine_top, coarse_top);
    Lanes step{};
    auto consider = [&](Lanes top, double cells) {
      // The block's first cell (blocks are a power of two cells wide, so this is exact).
      const Lanes i0 = floorLanes(i * (1 / cells)) * cells, j0 = floorLanes(j * (1 / cells)) * cells;
      const Lanes leave = lanesMin(timeToLeave(u, ray.u_rate, inverse_u_rate, i0, i0 + cells),
                                   timeToLeave(v, ray.v_rate, inverse_v_rate, j0, j0 + cells)) + 1e-9;
      const Lanes sink = ray.height_rate < 0 ? (top - height) * inverse_height_rate : broadcast(INFINITY);
      const Lanes longest = lanesMax(lanesMax(step, lanesMin(leave, sink)), broadcast(1e-9));
      step = (lanes & (height > top)) ? longest : step;
    };
    consider(tile_top, kTileCells);
    consider(coarse_top, SurfaceAtlas::kCoarseBlockCells);
    consider(fine_top, SurfaceAtlas::kFineBlockCells);
    return step;
  };
  auto readCorners = [&](LaneMask lanes) __attribute__((always_inline)) {
    constexpr double kRow = SurfaceAtlas::kTileCells + 1;  // grid points per row of a tile
    const LaneIntegers corner = addresses(heights_at, b * kRow + a);
    constexpr auto kStep = static_cast<std::int64_t>(sizeof(float));
    Lanes low_left, low_right, high_left, high_right;  // a row's two corners lie side by side
    gatherFloatPairs(corner, lanes, low_left, low_right);
    gatherFloatPairs(corner + static_cast<std::int64_t>(kRow) * kStep, lanes, high_left, high_right);
    h00 = lanes ? low_left : h00;
    h10 = lanes ? low_right : h10;
    h01 = lanes ? high_left : h01;
    h11 = lanes ? high_right : h11;
  };
  // Of `lanes` at t, those still on the atlas and on their part; the
  // others are done, missed or having left the part.
  auto stillOnPart = [&](LaneMask lanes, Lanes u, Lanes v) {
    const LaneMask on_atlas = onAtlas(lanes, u, v);
    marching &= ~(lanes & ~on_atlas);
    const LaneMask left = on_atlas & ((v < bounds.v_low) | (v > bounds.v_high));
    result.left_part |= left;
    result.t = left ? t : result.t;
    marching &= ~left;
    return on_atlas & ~left;
  };

  // Each turn of the loop takes every marching lane one step: a lane
  // between blocks, or come into a new cell, first finds where it is (the
  // single ray's outer loop, and the end of its cell-by-cell loop); then a
  // walking lane crosses its triangle. Placing both kinds together costs
  // one set of gathers per turn, not one for each kind.
  LaneMask new_cell{};  // the walking lanes come into a new cell
  while (any(marching)) {
    if (LaneMask lanes = marching & (~walking | new_cell); any(lanes)) {
      marching &= ~(lanes & (t > bounds.give_up));
      lanes &= marching;
      const Lanes u = uAt(t), v = vAt(t), height = heightAt(t);
      // Between blocks the cell is found from the position; a walking lane
      // knows it exactly (found afresh on the edge, rounding might give its
      // neighbour).
      const LaneMask placing = lanes & ~walking;
      i = placing ? floorLanes(u) : i;
      j = placing ? floorLanes(v) : j;
      lanes = stillOnPart(lanes, u, v);
      const LaneMask rising = lanes & placing & (ray.height_rate >= 0) & (height > bounds.highest_m);
      marching &= ~rising;
      lanes &= ~rising;
      // A block the lane clears: skip it.
      const Lanes step = safeStep(lanes, u, v, height);
      const LaneMask skipping = lanes & (step > 0);
      t = skipping ? t + step : t;
      walking &= ~skipping;
      lanes &= ~skipping;
      // The others walk their cell, from where they are.
      if (const LaneMask starting = lanes & ~walking; any(starting)) {
        diagonal = starting ? floorLanes(u - v) : diagonal;
        assignWhere(starting, edgeCrossings(u, ray.u_rate, inverse_u_rate, t), along_u);
        assignWhere(starting, edgeCrossings(v, ray.v_rate, inverse_v_rate, t), along_v);
        assignWhere(starting, edgeCrossings(u - v, diagonal_rate, inverse_diagonal_rate, t), across);
        walking |= starting;
      }
      readCorners(lanes);
    }
    LaneMask lanes = marching & walking;
    new_cell = LaneMask{};
    if (!any(lanes)) continue;
    // One triangle per walking lane.
    const LaneMask lower_triangle = diagonal >= i - j;
    const Lanes slope_u = lower_triangle ? h10 - h00 : h11 - h01;
    const Lanes slope_v = lower_triangle ? h11 - h10 : h01 - h00;
    auto aboveRelief = [&](Lanes at) {
      return heightAt(at) - (h00 + (uAt(at) - i) * slope_u + (vAt(at) - j) * slope_v);
    };
    const Lanes end = lanesMin(lanesMin(lanesMin(along_u.next_t, along_v.next_t), across.next_t), bottom_t);
    marching &= ~(lanes & ~(end - end == 0));  // an infinite end: rising along the normal
    lanes &= marching;
    const Lanes above_start = aboveRelief(t), above_end = aboveRelief(end);
    if (const LaneMask hitting = lanes & (above_end <= 0); any(hitting)) {
      const Lanes fraction = above_start <= 0 ? Lanes{} : above_start / (above_start - above_end);
      const Lanes hit = t + (end - t) * fraction, hit_u = uAt(hit), hit_v = vAt(hit);
      // The atlas at the crossing, as TileView::sample works it out.
      const Lanes fu = hit_u - i, fv = hit_v - j;
      const LaneMask lower = fu >= fv;
      constexpr double kCellsPerMetre = 1 / SurfaceAtlas::kSpacingM;
      result.slope_x = hitting ? (lower ? h10 - h00 : h11 - h01) * kCellsPerMetre : result.slope_x;
      result.slope_s = hitting ? (lower ? h11 - h10 : h01 - h00) * kCellsPerMetre : result.slope_s;
      hit_fu = hitting ? fu : hit_fu;
      hit_fv = hitting ? fv : hit_fv;
      result.t = hitting ? hit : result.t;
      result.s = hitting ? hit_v * SurfaceAtlas::kSpacingM : result.s;
      result.hit |= hitting;
      marching &= ~hitting;
      lanes &= ~hitting;
    }
    t = lanes ? end : t;
    // Over the cell's diagonal into its other triangle, or into the next cell.
    const LaneMask diagonal_crossed = lanes & (end == across.next_t);
    diagonal = diagonal_crossed ? diagonal + across.step : diagonal;
    advanceWhere(diagonal_crossed, across);
    lanes &= ~diagonal_crossed;
    const LaneMask along_u_crossed = lanes & (t == along_u.next_t), along_v_crossed = lanes & ~along_u_crossed;
    i = along_u_crossed ? i + along_u.step : i;
    advanceWhere(along_u_crossed, along_u);
    j = along_v_crossed ? j + along_v.step : j;
    advanceWhere(along_v_crossed, along_v);
    new_cell = lanes;
  }
  // The albedo at the crossings, bilinear between the corners of each
  // lane's last cell, as TileView::sample works it out.
  if (any(result.hit)) {
    const Lanes w00 = (1 - hit_fu) * (1 - hit_fv), w10 = hit_fu * (1 - hit_fv), w01 = (1 - hit_fu) * hit_fv,
                w11 = hit_fu * hit_fv;
    // Each corner holds red, green and blue in 16 bits each; the eight
    // bytes at a row's first corner and at four bytes further hold both
    // corners of the row (little-endian: the first channel lowest).
    static_assert(sizeof(*SurfaceAtlas::TileView{}.albedo) == 6 && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__);
    constexpr std::int64_t kCorner = 6, kRow = (SurfaceAtlas::kTileCells + 1) * kCorner;
    const LaneIntegers low_row = albedo_at + __builtin_convertvector(b * (SurfaceAtlas::kTileCells + 1) + a, LaneIntegers) * kCorner;
    auto channel = [](LaneIntegers word, int index) {
      return __builtin_convertvector((word >> (16 * index)) & 0xffff, Lanes);
    };
    const LaneIntegers low_first = gatherWords(low_row, result.hit), low_second = gatherWords(low_row + 4, result.hit);
    const LaneIntegers high_first = gatherWords(low_row + kRow, result.hit),
                       high_second = gatherWords(low_row + kRow + 4, result.hit);
    Lanes albedo[3];
    for (int c = 0; c < 3; ++c) {
      albedo[c] = w00 * channel(low_first, c) + w10 * channel(low_second, c + 1) + w01 * channel(high_first, c) +
                  w11 * channel(high_second, c + 1);
    }
    using FloatLanes = float __attribute__((vector_size(kLanes * sizeof(float))));
    for (int c = 0; c < 3; ++c) {
      result.albedo[c] = __builtin_convertvector(__builtin_convertvector(albedo[c] * (1 / 65535.0), FloatLanes), Lanes);
    }
  }
  return result;
}

}  // namespace hullmap
