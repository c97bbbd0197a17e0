// SPDX-License-Identifier: GPL-3.0-or-later
#include "tiling/tiled_reconstruction.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <exception>

#include "core/elapsed.h"
#include "core/error.h"
#include "core/progress.h"
#include "tiling/cloud_tiles.h"

namespace hullmap {
namespace {

// The methods orient their triangles arbitrarily: advancing front
// consistently but differently from tile to tile, scale space's alpha
// shape by the side of the sheet each triangle bounds. Each triangle is
// turned towards its points' normals (which face the cameras), so that
// pieces meet along their seams with opposite edges.
void faceTheCameras(std::vector<std::array<std::uint32_t, 3>>& triangles, const std::vector<Eigen::Vector3f>& positions,
                    const std::vector<Eigen::Vector3f>& normals) {
  for (auto& t : triangles) {
    const Eigen::Vector3f normal = (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    if (normal.dot(normals[t[0]] + normals[t[1]] + normals[t[2]]) < 0) std::swap(t[1], t[2]);
  }
}

// CGAL's advancing front emits its triangles in an order (and a rotation
// of each) that depends on memory addresses: it breaks ties between
// candidates by pointer. Each rotated to start at its lowest vertex, and
// sorted, the same triangles come out in the same order.
void sortTriangles(std::vector<std::array<std::uint32_t, 3>>& triangles) {
  for (auto& t : triangles) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  std::sort(triangles.begin(), triangles.end());
}

struct TileContribution {
  std::vector<std::array<std::uint32_t, 3>> triangles;  // numbered as in the cloud
  double seconds = 0;
};

// Meshes one tile: returns its triangles (those whose centroids lie in its
// cube), numbered as in the cloud. `points` are the cloud's points as they
// were, which decide what a tile holds; `placed`, where the method meshes
// them (smoothForReconstruction).
TileContribution meshTile(const CloudTile& tile, const std::vector<Eigen::Vector3f>& points,
                          const std::vector<Eigen::Vector3f>& placed, const std::vector<Eigen::Vector3f>& normals,
                          const ReconstructionOptions& reconstruction) {
  std::vector<Eigen::Vector3f> tile_points, tile_normals;
  tile_points.reserve(tile.points.size());
  tile_normals.reserve(tile.points.size());
  for (std::uint32_t index : tile.points) {
    tile_points.push_back(placed[index]);
    tile_normals.push_back(normals[index]);
  }
  std::vector<std::array<std::uint32_t, 3>> triangles = reconstructSurface(tile_points, reconstruction);
  faceTheCameras(triangles, tile_points, tile_normals);
  TileContribution contribution;
  for (const auto& triangle : triangles) {
    // The centroid of the points as they are in the cloud decides: the
    // same in every tile that makes this triangle.
    std::array<std::uint32_t, 3> global{};
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (int corner = 0; corner < 3; ++corner) {
      global[corner] = tile.points[triangle[corner]];
      centroid += points[global[corner]] / 3;
    }
    if (tile.core.contains(centroid)) contribution.triangles.push_back(global);
  }
  sortTriangles(contribution.triangles);
  return contribution;
}

}  // namespace

TiledSurface reconstructTiles(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                              const ReconstructionOptions& reconstruction, const TilingOptions& tiling) {
  const std::vector<CloudTile> tiles = cutIntoTiles(points, tiling.tile_m, tiling.overlap_m);
  TiledSurface surface;
  surface.positions = smoothForReconstruction(points, reconstruction);
  std::vector<TileContribution> contributions(tiles.size());
  Progress progress("mesh: tiles", static_cast<long>(tiles.size()));
  // The mesh must not depend on the schedule: each tile's triangles go to
  // its own slot, joined in the tiles' order afterwards. A method that
  // fails (CGAL throws on a broken precondition) fails the whole mesh.
  std::vector<std::exception_ptr> failures(tiles.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long t = 0; t < static_cast<long>(tiles.size()); ++t) {
    const auto start = std::chrono::steady_clock::now();
    try {
      contributions[t] = meshTile(tiles[t], points, surface.positions, normals, reconstruction);
    } catch (...) {
      failures[t] = std::current_exception();
    }
    contributions[t].seconds = secondsSince(start);
#pragma omp critical(tile_progress)
    progress.advance();
  }
  rethrowFirst(failures);
  progress.finish();

  for (TileContribution& contribution : contributions) {
    surface.triangles.insert(surface.triangles.end(), contribution.triangles.begin(), contribution.triangles.end());
    surface.tile_seconds.push_back(contribution.seconds);
    surface.tiles_without_surface += contribution.triangles.empty() ? 1 : 0;
    contribution = TileContribution();
  }
  return surface;
}

}  // namespace hullmap
