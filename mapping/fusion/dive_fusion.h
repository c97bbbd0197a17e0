// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fusion/cloud_filters.h"
#include "fusion/multi_view_fusion.h"

namespace hullmap {

struct DiveFusionOptions {
  std::string dive;          // the dive folder
  std::string depth_folder;  // its depth maps (hullmap stereo's output)
  std::string poses;         // TUM: world_from_camera of the left camera, one pose per frame
  std::string output;        // the fused cloud's PLY (must not exist)
  FusionOptions fusion;
  double voxel_m = 0.001;           // points in one cube of this side merged; 0: none
  double tile_m = 1.0;              // the side of the cubes the world is fused in, side by side
  CloudFilterOptions filters;
};

struct TileSummary {
  Eigen::Vector3i cell = Eigen::Vector3i::Zero();  // the tile's index in the grid of tile_m cubes
  size_t frames = 0;        // frames that see it
  long seeds = 0;
  long fused = 0;           // points the depth maps agreed on
  long after_voxels = 0;
  long outliers = 0;
  long kept = 0;            // written
  double seconds = 0;
  double seconds_loading = 0;    // reading and preparing its frames
  double seconds_fusing = 0;     // fuseRegion
  double seconds_filtering = 0;  // voxels, outliers and normals
};

struct DiveFusionSummary {
  size_t frames = 0;
  long depth_pixels = 0;    // valid pixels of all depth maps: the points in
  long points = 0;          // the points written
  FusionCounts counts;
  std::vector<TileSummary> tiles;
  double seconds = 0;
};

// `hullmap fuse`: the depth maps of a dive placed in the world by their
// poses and fused (multi_view_fusion.h) tile by tile, so that memory holds
// the frames of the tiles being fused, not the dive's: each cube of tile_m
// is fused from the seeds in it (every other frame's pixels may join
// them), its points merged per voxel, filtered for outliers (PCL) and
// given normals (PCL, turned towards their cameras), and written. Tiles
// are fused side by side on every core and written in their order, so the
// cloud is the same, byte for byte, on any number of threads. A tile's
// filters see only its own points, so a point within a few millimetres of
// a tile's face has neighbours on one side only; on a surface that is
// still a plane fit, and the outlier filter compares mean distances, which
// grow there by at most the spacing of the points. Progress on standard
// error.
// InputError naming the file and the problem, before any output: a dive
// that `dive check` refuses, a frame without its depth or confidence map or
// one of another size, a frame without a pose (matched by timestamp), a
// pose file that cannot be read, an output that cannot be written.
DiveFusionSummary fuseDive(const DiveFusionOptions& options);

}  // namespace hullmap
