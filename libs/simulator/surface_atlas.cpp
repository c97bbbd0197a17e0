// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/surface_atlas.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <thread>
#include <vector>

namespace hullmap {
namespace {

constexpr int kTilePoints = SurfaceAtlas::kTileCells + 1;  // grid points per tile side, shared edges included
constexpr int kCoarsePerTile = SurfaceAtlas::kTileCells / SurfaceAtlas::kCoarseBlockCells;
constexpr int kFinePerTile = SurfaceAtlas::kTileCells / SurfaceAtlas::kFineBlockCells;

// Where a covered coordinate falls on the grid: the cell (the last one
// where rounding would push a point on the far edge past it), and the
// fraction across it.
struct GridPosition {
  std::int64_t cell;
  double fraction;
};
GridPosition gridPosition(double coordinate, std::int64_t cells) {
  constexpr double kCellsPerMetre = 1 / SurfaceAtlas::kSpacingM;
  const double u = coordinate * kCellsPerMetre;
  const double cell = std::min(std::floor(u), static_cast<double>(cells - 1));
  return {static_cast<std::int64_t>(cell), u - cell};
}

std::int64_t floorDivide(std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

// A slot's mark while one thread computes its tile: never dereferenced.
SurfaceAtlas::Tile* const SurfaceAtlas::kBeingComputed = reinterpret_cast<SurfaceAtlas::Tile*>(alignof(std::max_align_t));

struct SurfaceAtlas::Tile {
  std::vector<float> height;                          // kTilePoints^2, row j, column i
  std::vector<std::array<std::uint16_t, 3>> albedo;   // the same points, 1/65535 steps
  float highest;
  std::vector<float> block_highest;  // TileView::block_highest
  mutable std::atomic<int> last_used{0};

  float heightAt(int a, int b) const { return height[static_cast<size_t>(b) * kTilePoints + a]; }
};

SurfaceAtlas::SurfaceAtlas(const HullAppearance& appearance, double length_m, double section_length_m)
    : appearance_(appearance),
      length_m_(length_m),
      section_length_m_(section_length_m),
      tiles_x_(static_cast<std::int64_t>(std::ceil(length_m / (kTileCells * kSpacingM)))),
      tiles_s_(static_cast<std::int64_t>(std::ceil(section_length_m / (kTileCells * kSpacingM)))),
      tiles_(new std::atomic<Tile*>[static_cast<size_t>(tiles_x_ * tiles_s_)]) {
  for (std::int64_t k = 0; k < tiles_x_ * tiles_s_; ++k) tiles_[k].store(nullptr);
}

SurfaceAtlas::~SurfaceAtlas() {
  for (std::int64_t k = 0; k < tiles_x_ * tiles_s_; ++k) {
    if (Tile* resident = tiles_[k].load(); resident != kBeingComputed) delete resident;
  }
}

std::unique_ptr<SurfaceAtlas::Tile> SurfaceAtlas::computeTile(std::int64_t tile_i, std::int64_t tile_j) const {
  auto tile = std::make_unique<Tile>();
  tile->height.resize(kTilePoints * kTilePoints);
  tile->albedo.resize(kTilePoints * kTilePoints);
  for (int b = 0; b < kTilePoints; ++b) {
    for (int a = 0; a < kTilePoints; ++a) {
      const double x = (tile_i * kTileCells + a) * kSpacingM, s = (tile_j * kTileCells + b) * kSpacingM;
      const SurfaceDetail detail = appearance_.detailAt(x, s);
      const size_t k = static_cast<size_t>(b) * kTilePoints + a;
      tile->height[k] = detail.height_m;
      for (int c = 0; c < 3; ++c) {
        tile->albedo[k][c] = static_cast<std::uint16_t>(std::lround(65535.0 * std::clamp(detail.albedo[c], 0.0f, 1.0f)));
      }
    }
  }
  auto highestOver = [&](int cells, int per_tile) {
    std::vector<float> highest(per_tile * per_tile);
    for (int bj = 0; bj < per_tile; ++bj) {
      for (int bi = 0; bi < per_tile; ++bi) {
        float top = -INFINITY;
        for (int b = bj * cells; b <= (bj + 1) * cells; ++b) {
          for (int a = bi * cells; a <= (bi + 1) * cells; ++a) top = std::max(top, tile->heightAt(a, b));
        }
        highest[bj * per_tile + bi] = top;
      }
    }
    return highest;
  };
  const std::vector<float> fine_highest = highestOver(kFineBlockCells, kFinePerTile);
  const std::vector<float> coarse_highest = highestOver(kCoarseBlockCells, kCoarsePerTile);
  // Side by side, so that a tracer reads both at once.
  tile->block_highest.resize(2 * fine_highest.size());
  constexpr int kFinePerCoarse = SurfaceAtlas::kCoarseBlockCells / SurfaceAtlas::kFineBlockCells;
  for (int fj = 0; fj < kFinePerTile; ++fj) {
    for (int fi = 0; fi < kFinePerTile; ++fi) {
      const int fine = fj * kFinePerTile + fi;
      tile->block_highest[2 * fine] = fine_highest[fine];
      tile->block_highest[2 * fine + 1] = coarse_highest[fj / kFinePerCoarse * kCoarsePerTile + fi / kFinePerCoarse];
    }
  }
  tile->highest = *std::max_element(coarse_highest.begin(), coarse_highest.end());
  return tile;
}

const SurfaceAtlas::Tile& SurfaceAtlas::tile(std::int64_t tile_i, std::int64_t tile_j) const {
  std::atomic<Tile*>& slot = tiles_[tile_j * tiles_x_ + tile_i];
  Tile* found = slot.load(std::memory_order_acquire);
  if (!found) {
    // The first thread to need the tile claims its slot and computes it;
    // the others wait for it rather than computing it again.
    Tile* expected = nullptr;
    if (slot.compare_exchange_strong(expected, kBeingComputed, std::memory_order_acq_rel)) {
      found = computeTile(tile_i, tile_j).release();
      slot.store(found, std::memory_order_release);
    } else {
      found = expected;
    }
  }
  while (found == kBeingComputed) {
    std::this_thread::yield();
    found = slot.load(std::memory_order_acquire);
  }
  // Written only when it changes, so that threads reading one tile do not
  // contend for its cache line.
  if (found->last_used.load(std::memory_order_relaxed) != frame_) found->last_used.store(frame_, std::memory_order_relaxed);
  return *found;
}

float SurfaceAtlas::gridHeight(std::int64_t i, std::int64_t j) const {
  const std::int64_t ti = std::min(floorDivide(i, kTileCells), tiles_x_ - 1);
  const std::int64_t tj = std::min(floorDivide(j, kTileCells), tiles_s_ - 1);
  return tile(ti, tj).heightAt(static_cast<int>(i - ti * kTileCells), static_cast<int>(j - tj * kTileCells));
}

SurfaceAtlas::TileView SurfaceAtlas::tileView(std::int64_t tile_i, std::int64_t tile_j) const {
  const Tile& t = tile(tile_i, tile_j);
  return {t.height.data(), t.albedo.data(), t.block_highest.data(), t.highest};
}

double SurfaceAtlas::height(double x, double s) const { return sample(x, s, false).relief.height_m; }

SurfaceAtlas::Sample SurfaceAtlas::sample(double x, double s, bool with_albedo) const {
  const GridPosition gx = gridPosition(x, gridPointsX()), gs = gridPosition(s, gridPointsS());
  const std::int64_t ti = floorDivide(gx.cell, kTileCells), tj = floorDivide(gs.cell, kTileCells);
  return tileView(ti, tj).sample(static_cast<int>(gx.cell - ti * kTileCells), static_cast<int>(gs.cell - tj * kTileCells),
                                 gx.fraction, gs.fraction, with_albedo);
}

SurfaceAtlas::Sample SurfaceAtlas::TileView::sample(int a, int b, double fu, double fv, bool with_albedo) const {
  const double h00 = height(a, b), h10 = height(a + 1, b), h01 = height(a, b + 1), h11 = height(a + 1, b + 1);
  constexpr double kCellsPerMetre = 1 / kSpacingM;
  Sample result;
  HeightSample& relief = result.relief;
  if (fu >= fv) {  // the triangle (0,0) (1,0) (1,1)
    relief.slope_x = (h10 - h00) * kCellsPerMetre;
    relief.slope_s = (h11 - h10) * kCellsPerMetre;
  } else {  // the triangle (0,0) (0,1) (1,1)
    relief.slope_x = (h11 - h01) * kCellsPerMetre;
    relief.slope_s = (h01 - h00) * kCellsPerMetre;
  }
  relief.height_m = h00 + (fu * relief.slope_x + fv * relief.slope_s) * kSpacingM;
  if (with_albedo) {
    // Bilinear between the cell's corners, in the arithmetic that the
    // renderer's lanes repeat (flat_relief_march_lanes.cpp).
    const std::array<std::uint16_t, 3>* corners = albedo + static_cast<size_t>(b) * kTilePoints + a;
    const double w00 = (1 - fu) * (1 - fv), w10 = fu * (1 - fv), w01 = (1 - fu) * fv, w11 = fu * fv;
    for (int c = 0; c < 3; ++c) {
      result.albedo[c] = static_cast<float>((w00 * corners[0][c] + w10 * corners[1][c] + w01 * corners[kTilePoints][c] +
                                             w11 * corners[kTilePoints + 1][c]) *
                                            (1 / 65535.0));
    }
  }
  return result;
}

SurfaceAtlas::Block SurfaceAtlas::blockBelow(double x, double s, double height_m) const {
  const GridPosition gx = gridPosition(x, gridPointsX()), gs = gridPosition(s, gridPointsS());
  const std::int64_t ti = floorDivide(gx.cell, kTileCells), tj = floorDivide(gs.cell, kTileCells);
  const TileView view = tileView(ti, tj);
  const int a = static_cast<int>(gx.cell - ti * kTileCells), b = static_cast<int>(gs.cell - tj * kTileCells);
  auto square = [&](float highest, int cells) {
    const std::int64_t bi = floorDivide(gx.cell, cells), bj = floorDivide(gs.cell, cells);
    const double size = cells * kSpacingM;
    return Block{highest, bi * size, (bi + 1) * size, bj * size, (bj + 1) * size};
  };
  if (view.highest < height_m) return square(view.highest, kTileCells);
  if (const float coarse = view.coarseHighest(a, b); coarse < height_m) return square(coarse, kCoarseBlockCells);
  return square(view.fineHighest(a, b), kFineBlockCells);
}

void SurfaceAtlas::prepareTilesAt(const std::vector<Eigen::Vector2d>& points) const {
  std::vector<std::int64_t> missing;  // slots, tile_j * tiles_x_ + tile_i
  for (const Eigen::Vector2d& point : points) {
    if (!covers(point.x(), point.y())) continue;
    const std::int64_t tile_i = floorDivide(gridPosition(point.x(), gridPointsX()).cell, kTileCells);
    const std::int64_t tile_j = floorDivide(gridPosition(point.y(), gridPointsS()).cell, kTileCells);
    const std::int64_t slot = tile_j * tiles_x_ + tile_i;
    if (!tiles_[slot].load(std::memory_order_acquire)) missing.push_back(slot);
  }
  std::sort(missing.begin(), missing.end());
  missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t k = 0; k < missing.size(); ++k) {
    tile(missing[k] % tiles_x_, missing[k] / tiles_x_);
  }
}

void SurfaceAtlas::beginFrame() {
  for (std::int64_t k = 0; k < tiles_x_ * tiles_s_; ++k) {
    Tile* resident = tiles_[k].load();
    if (resident && resident != kBeingComputed && resident->last_used.load() < frame_ - 1) {
      tiles_[k].store(nullptr);
      delete resident;
    }
  }
  ++frame_;
}

std::size_t SurfaceAtlas::residentBytes() const {
  std::size_t bytes = 0;
  for (std::int64_t k = 0; k < tiles_x_ * tiles_s_; ++k) {
    if (Tile* resident = tiles_[k].load(); resident && resident != kBeingComputed) {
      bytes += sizeof(Tile) + kTilePoints * kTilePoints * (sizeof(float) + 3 * sizeof(std::uint16_t)) +
               2 * kFinePerTile * kFinePerTile * sizeof(float);
    }
  }
  return bytes;
}

}  // namespace hullmap
