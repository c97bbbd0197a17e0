// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/dive_frames.h"

#include <cstdio>

#include "core/error.h"
#include "dataset/depth_map_file.h"
#include "dataset/frame_poses.h"

namespace hullmap {
namespace {

// Every frame's depth and confidence map exists; InputError listing those missing.
void checkDepthMapsPresent(const std::string& folder, size_t frames) {
  std::string missing;
  size_t count = 0;
  for (size_t k = 0; k < frames; ++k) {
    const std::string stem = depthMapStem(folder, k);
    for (const std::string& path : {stem + ".tiff", stem + "_confidence.tiff"}) {
      std::FILE* file = std::fopen(path.c_str(), "rb");
      if (file) {
        std::fclose(file);
        continue;
      }
      if (count++ < 10) missing += "\n  " + path;
    }
  }
  if (count > 0) {
    throw InputError(folder + ": " + std::to_string(count) + " depth or confidence maps missing (run `hullmap stereo` "
                     "for their frames):" + missing + (count > 10 ? "\n  ..." : ""));
  }
}

}  // namespace

DiveFrames::DiveFrames(const std::string& dive, const std::string& depth_folder, const std::string& poses)
    : loaded_(loadDive(dive)), depth_folder_(depth_folder) {
  const size_t frame_count = loaded_.dive.frames.size();
  poses_ = framePoses(loaded_, poses);
  checkDepthMapsPresent(depth_folder, frame_count);
  const LoadedDive::FrameRigs rigs = loaded_.frameRigs();
  camera_of_.resize(frame_count);
  rays_of_.resize(frame_count);
  for (size_t k = 0; k < frame_count; ++k) {
    camera_of_[k] = std::shared_ptr<const RefractiveCamera>(rigs.rig_of[k], &rigs.rig_of[k]->left);
    // The first frame of each run of alike water makes the run's rays.
    const bool run_goes_on = k > 0 && rigs.run_of[k] == rigs.run_of[k - 1];
    rays_of_[k] = run_goes_on ? rays_of_[k - 1] : std::make_shared<const PixelRays>(*camera_of_[k], Channel::kGreen);
  }
}

FusionFrame DiveFrames::withDepth(size_t k) const {
  const ImageSize& size = loaded_.rig.left.imageSize();
  FusionFrame frame;
  frame.world_from_camera = poses_[k];
  frame.camera_from_world = poses_[k].inverse();
  frame.camera = camera_of_[k];
  frame.rays = rays_of_[k];
  frame.depth = readDepthMapFile(depthMapStem(depth_folder_, k) + ".tiff", size.width, size.height);
  return frame;
}

FusionFrame DiveFrames::complete(size_t k) const {
  const ImageSize& size = loaded_.rig.left.imageSize();
  FusionFrame frame = withDepth(k);
  frame.confidence =
      readDepthMapFile(depthMapStem(depth_folder_, k) + "_confidence.tiff", size.width, size.height);
  frame.colour = loaded_.readColourImage(k, true);
  return frame;
}

}  // namespace hullmap
