// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "simulator/hull_appearance.h"

namespace hullmap {

// The hull's surface detail (hull_appearance.h) sampled on a 0.5 mm grid in
// surface coordinates (x, s), so that a ray costs a few table reads rather
// than the procedural evaluation, which is several hundred times dearer.
//
// The relief is defined by this grid: each grid cell is split along its
// diagonal from (i, j) to (i + 1, j + 1) into two triangles over which the
// height is linear. The ray tracer (hull_scene.h), the depth maps and the
// ground-truth mesh (hull_mesh.h) all use that one surface.
//
// Tiles of 256 x 256 cells are computed when a ray first needs them, from
// any thread (the first to need one claims it atomically, others wait for
// it), and released when unused for two frames, which keeps memory bounded
// on long surveys.
class SurfaceAtlas {
 public:
  static constexpr double kSpacingM = 0.0005;
  static constexpr int kTileCells = 256;
  // The tile's highest relief is kept for the tile and for its blocks of
  // 32 x 32 and of 4 x 4 cells, so that rays cross relief-free space in
  // long steps.
  static constexpr int kCoarseBlockCells = 32;
  static constexpr int kFineBlockCells = 4;

  // Covers x in [0, length_m] and s in [0, section_length_m].
  SurfaceAtlas(const HullAppearance& appearance, double length_m, double section_length_m);
  ~SurfaceAtlas();
  SurfaceAtlas(const SurfaceAtlas&) = delete;
  SurfaceAtlas& operator=(const SurfaceAtlas&) = delete;

  bool covers(double x, double s) const { return x >= 0 && s >= 0 && x < length_m_ && s < section_length_m_; }
  // The last grid point along x and along s (the tiles reach past the hull's end).
  std::int64_t gridPointsX() const { return tiles_x_ * kTileCells; }
  std::int64_t gridPointsS() const { return tiles_s_ * kTileCells; }

  struct HeightSample {
    double height_m = 0;
    double slope_x = 0, slope_s = 0;  // dh/dx and dh/ds on the triangle
  };
  struct Sample {
    HeightSample relief;
    Eigen::Vector3f albedo;  // bilinear between grid points
  };
  // At a covered point; the albedo only if asked for.
  Sample sample(double x, double s, bool with_albedo) const;
  double height(double x, double s) const;
  // A square of cells and its highest relief.
  struct Block {
    float highest_m;
    double x0, x1, s0, s1;
  };
  // The largest block holding (x, s) (the tile, a coarse or a fine block)
  // whose relief lies wholly below `height_m`; the fine block if none does.
  Block blockBelow(double x, double s, double height_m) const;
  // The height at grid point (i, j), at (i kSpacingM, j kSpacingM), for
  // the points of covered cells.
  float gridHeight(std::int64_t i, std::int64_t j) const;

  // Direct reads of one tile, for a tracer that walks the grid cell by
  // cell; valid until the next beginFrame(). (a, b) counts cells from the
  // tile's first, 0 to kTileCells for grid points, to kTileCells - 1 for cells.
  struct TileView {
    const float* heights;  // (kTileCells + 1)^2 grid points, row b, column a
    const std::array<std::uint16_t, 3>* albedo;  // the same points, in 1/65535 steps
    // Per fine block, row by row: its highest relief, then its coarse block's.
    const float* block_highest;
    float highest;

    float height(int a, int b) const { return heights[b * (kTileCells + 1) + a]; }
    const std::array<std::uint16_t, 3>& albedoAt(int a, int b) const { return albedo[b * (kTileCells + 1) + a]; }
    // The highest relief of the coarse and of the fine block holding cell (a, b).
    static int fineBlock(int a, int b) { return b / kFineBlockCells * (kTileCells / kFineBlockCells) + a / kFineBlockCells; }
    float fineHighest(int a, int b) const { return block_highest[2 * fineBlock(a, b)]; }
    float coarseHighest(int a, int b) const { return block_highest[2 * fineBlock(a, b) + 1]; }
    // At fraction (fu, fv) across cell (a, b).
    Sample sample(int a, int b, double fu, double fv, bool with_albedo) const;
  };
  // The tile of cells tile_i kTileCells to (tile_i + 1) kTileCells - 1
  // along x, and likewise along s.
  TileView tileView(std::int64_t tile_i, std::int64_t tile_j) const;

  // Builds the missing tiles that hold these covered points (x, s), all
  // threads at once, a tile per thread; points not covered are passed over.
  void prepareTilesAt(const std::vector<Eigen::Vector2d>& points) const;

  // Call between frames, never while rendering: releases the tiles that no
  // ray has needed during this frame and the one before.
  void beginFrame();
  // The memory the resident tiles take.
  std::size_t residentBytes() const;

 private:
  struct Tile;
  static Tile* const kBeingComputed;
  const Tile& tile(std::int64_t tile_i, std::int64_t tile_j) const;
  std::unique_ptr<Tile> computeTile(std::int64_t tile_i, std::int64_t tile_j) const;

  const HullAppearance& appearance_;
  double length_m_, section_length_m_;
  std::int64_t tiles_x_, tiles_s_;
  std::unique_ptr<std::atomic<Tile*>[]> tiles_;
  int frame_ = 0;
};

}  // namespace hullmap
