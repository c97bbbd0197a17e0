// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

namespace hullmap {

struct DiveRestorationOptions {
  std::string dive;
  std::string poses;   // TUM: world_from_camera of the left camera
  std::string mesh;    // PLY, world frame (hullmap mesh's output)
  std::string output;  // a folder that must not exist yet
  std::string frames = "all";  // dataset/frame_list.h
};

// How far a channel's sample lies from where that channel truly sees the
// green channel's surface point, px, over the restored pixels.
struct ChannelMisalignment {
  long pixels = 0;
  double median_px = 0, p99_px = 0, max_px = 0;
};

struct DiveRestorationSummary {
  size_t frames = 0;           // restored, each with both cameras
  long pixels = 0;             // raw pixels of the restored images
  long pixels_corrected = 0;   // ... whose red and blue were resampled
  long pinhole_pixels_seen = 0;  // virtual pinhole pixels that show the surface
  // Against the simulator's true depth, where the dive has it (else
  // pixels 0): the raw images' misalignment, and what is left of it.
  ChannelMisalignment red_before, blue_before, red_after, blue_after;
  double seconds = 0;
};

// Restores the dive's images (restoration/image_restoration.h), both
// cameras of each chosen frame, with the mesh's surface, into
// OUT/corrected/{left,right}/FRAME.png (chromatic aberration removed,
// the raw geometry kept) and OUT/pinhole/{left,right}/FRAME.png (the
// virtual pinhole's image, RGBA, transparent where no surface is seen)
// with FRAME.json beside each (its intrinsics and world pose), and
// OUT/restore.json (the summary). The folder appears whole or not at all.
// InputError naming the file and the problem, before any image is
// restored: a dive that `dive check` refuses, a frame without a pose, a
// pose that is not finite, a mesh that cannot be read or has no face, a
// frame list the dive does not have, an output that exists or cannot be
// written. Shows progress.
DiveRestorationSummary restoreDive(const DiveRestorationOptions& options);

}  // namespace hullmap
