// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <memory>
#include <vector>

#include "camera/refractive_camera.h"
#include "dataset/loaded_dive.h"

namespace hullmap {

// One image of a dive: a camera of one frame, with the frame's water and
// pose. The texturing stage takes its colours from such views; the
// coverage report counts how many of them see each face.
struct FrameView {
  size_t frame = 0;
  bool left = true;
  std::shared_ptr<const RefractiveCamera> camera;
  RigidTransform world_from_camera, camera_from_world;
};

// Both cameras of every frame (left, right, frame after frame) but the
// `excluded` ones (ascending; for example frames kept apart to judge a
// texture by);
// `poses` are the left camera's world_from_camera (dataset/frame_poses.h).
std::vector<FrameView> frameViews(const LoadedDive& dive, const std::vector<RigidTransform>& poses,
                                  const std::vector<size_t>& excluded = {});

}  // namespace hullmap
