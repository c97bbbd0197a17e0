// SPDX-License-Identifier: GPL-3.0-or-later
#include "tiling/tiled_reconstruction.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>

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
// cube) and places the points it owns in `positions`.
TileContribution meshTile(const CloudTile& tile, int tile_index, double overlap_m, const std::vector<int>& owner,
                          const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                          const ReconstructionOptions& reconstruction, std::vector<Eigen::Vector3f>& positions) {
  // The points within the overlap of its cube are meshed, each smoothed
  // from its neighbours among every point the tile holds.
  Eigen::AlignedBox3f meshed_box = tile.core;
  meshed_box.min().array() -= static_cast<float>(overlap_m);
  meshed_box.max().array() += static_cast<float>(overlap_m);
  std::vector<std::uint32_t> meshed;  // into tile.points
  std::vector<Eigen::Vector3f> smoothed;
  smoothed.reserve(tile.points.size());
  for (std::uint32_t k = 0; k < tile.points.size(); ++k) {
    smoothed.push_back(points[tile.points[k]]);
    if (meshed_box.contains(smoothed.back())) meshed.push_back(k);
  }
  smoothForReconstruction(smoothed, meshed, reconstruction);
  std::vector<Eigen::Vector3f> meshed_points, meshed_normals;
  meshed_points.reserve(meshed.size());
  meshed_normals.reserve(meshed.size());
  for (std::uint32_t k : meshed) {
    meshed_points.push_back(smoothed[k]);
    meshed_normals.push_back(normals[tile.points[k]]);
  }
  std::vector<std::array<std::uint32_t, 3>> triangles = reconstructSurface(meshed_points, reconstruction);
  faceTheCameras(triangles, meshed_points, meshed_normals);
  // The points outside the cube have their full neighbourhood in their
  // own tile: that one places them.
  for (std::uint32_t k = 0; k < tile.points.size(); ++k) {
    if (owner[tile.points[k]] == tile_index) positions[tile.points[k]] = smoothed[k];
  }
  TileContribution contribution;
  for (const auto& triangle : triangles) {
    // The centroid of the points as they are in the cloud decides: the
    // same in every tile that makes this triangle.
    std::array<std::uint32_t, 3> global{};
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (int corner = 0; corner < 3; ++corner) {
      global[corner] = tile.points[meshed[triangle[corner]]];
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
  const std::vector<CloudTile> tiles =
      cutIntoTiles(points, tiling.tile_m, std::max(tiling.overlap_m, tiling.smoothing_overlap_m));
  const TileOwnership ownership(tiles, tiling.tile_m);
  std::vector<int> owner(points.size());
  for (size_t i = 0; i < points.size(); ++i) owner[i] = ownership.ownerOf(points[i]);

  TiledSurface surface;
  surface.positions = points;
  std::vector<TileContribution> contributions(tiles.size());
  Progress progress("mesh: tiles", static_cast<long>(tiles.size()));
  // The mesh must not depend on the schedule: each tile's triangles go to
  // its own slot, joined in the tiles' order afterwards.
#pragma omp parallel for schedule(dynamic, 1)
  for (long t = 0; t < static_cast<long>(tiles.size()); ++t) {
    const auto start = std::chrono::steady_clock::now();
    contributions[t] =
        meshTile(tiles[t], static_cast<int>(t), tiling.overlap_m, owner, points, normals, reconstruction,
                 surface.positions);
    contributions[t].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
#pragma omp critical(tile_progress)
    progress.advance();
  }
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
