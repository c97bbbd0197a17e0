// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "reconstruction/surface_reconstruction.h"

namespace hullmap {

struct TilingOptions {
  double tile_m = 0.25;     // the side of a tile's cube
  double overlap_m = 0.02;  // the points round the cube meshed with it
};

// The surface of a whole cloud, stitched from its tiles' pieces.
struct TiledSurface {
  std::vector<Eigen::Vector3f> positions;  // one per point of the cloud, where it was meshed
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<double> tile_seconds;  // in the tiles' order
  long tiles_without_surface = 0;    // tiles with points whose method gave no triangle
};

// Meshes the cloud tile by tile (tiling/cloud_tiles.h), side by side on
// every core, so that no reconstruction ever holds more than a tile and
// its overlap. The points are first placed for the method
// (smoothForReconstruction), once for the whole cloud. Each tile keeps the triangles whose centroids lie in its
// cube, each turned towards its points' `normals` (which face the cameras).
// Neighbouring tiles build their triangles on the same points, numbered
// as in the cloud, so the pieces join along the seam wherever the two
// triangulated it alike (the overlap gives them the same neighbourhoods
// there); where they did not, the cleanup refuses the faces that would
// cross and fills the gaps. On one thread the same cloud gives
// the same triangles, in the same order, on every run; on several, CGAL's
// advancing front (which breaks ties between candidates by pointer, and
// so by where each thread's allocator put them) may choose a few
// triangles differently from run to run.
TiledSurface reconstructTiles(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                              const ReconstructionOptions& reconstruction, const TilingOptions& tiling);

}  // namespace hullmap
