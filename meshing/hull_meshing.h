// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

#include "cleanup/mesh_cleanup.h"
#include "reconstruction/surface_reconstruction.h"
#include "tiling/tiled_reconstruction.h"

namespace hullmap {

struct HullMeshingOptions {
  std::string cloud;   // the fused cloud (hullmap fuse's PLY)
  std::string output;  // the mesh's PLY (must not exist)
  double spacing_m = 0.003;  // the points averaged in cubes of this side first (point_thinning.h); 0: none
  ReconstructionOptions reconstruction;
  TilingOptions tiling;
  MeshCleanupOptions cleanup;
};

struct HullMeshingSummary {
  long points = 0;
  long points_thinned = 0;  // after averaging to spacing_m
  long tiles = 0;
  long tiles_without_surface = 0;
  double seconds_slowest_tile = 0;
  long faces_reconstructed = 0;
  MeshCleanupCounts cleanup;
  long vertices = 0, faces = 0;
  double area_m2 = 0;
  double seconds_reconstruction = 0, seconds_cleanup = 0, seconds = 0;
};

// `hullmap mesh`: the fused cloud averaged to spacing_m
// (reconstruction/point_thinning.h), its surface by the chosen method tile
// by tile (tiling/tiled_reconstruction.h, which turns the faces towards
// the cameras), cleaned and decimated (cleanup/mesh_cleanup.h); each vertex
// with its point's colour, each face with the views of its vertices (their
// mean, rounded), vertex normals from the faces round them; written as a
// binary PLY (triangle_mesh.h). InputError, before any work, for a cloud
// that cannot be read or is empty and an output that cannot be written.
HullMeshingSummary meshCloud(const HullMeshingOptions& options);

}  // namespace hullmap
