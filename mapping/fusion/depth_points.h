// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>

namespace hullmap {

struct DepthPointsOptions {
  std::string dive;          // the dive folder
  std::string depth_folder;  // its depth maps (hullmap stereo's output)
  std::string poses;         // TUM: world_from_camera of the left camera
  std::string output;        // PLY (must not exist)
  int stride = 2;            // every stride-th pixel in each direction
};

struct DepthPointsSummary {
  size_t frames = 0;
  long points = 0;
  double seconds = 0;
};

// `hullmap points`: the depth maps placed in the world as they are, without
// fusion: every `stride`-th valid pixel of every frame at its exact back
// projection (green channel) and depth, by its frame's pose; written as a
// fused-cloud PLY (fused_cloud.h) whose normal is the unit vector from the
// point towards its camera (not a surface normal: what a tool that
// estimates normals needs to turn them), colour the image's, confidence the
// matcher's, views 1. This is how a tool that knows no refraction (Open3D,
// in `bench mesh`) gets the depth maps' points: a pinhole back projection
// of a refractive depth map would place them wrongly. InputError, before
// any output, as for `hullmap fuse`.
DepthPointsSummary writeDepthPoints(const DepthPointsOptions& options);

}  // namespace hullmap
