// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <memory>
#include <vector>

#include "camera/refractive_camera.h"
#include "dataset/loaded_dive.h"

namespace hullmap {

// One image a texture may come from: a camera of one frame, with the
// frame's water and pose.
struct TextureView {
  size_t frame = 0;
  bool left = true;
  std::shared_ptr<const RefractiveCamera> camera;
  RigidTransform world_from_camera, camera_from_world;
};

// Both cameras of every frame (left, right, frame after frame) but the
// `excluded` ones (ascending; frames kept apart to judge the texture by);
// `poses` are the left camera's world_from_camera (dataset/frame_poses.h).
std::vector<TextureView> textureViews(const LoadedDive& dive, const std::vector<RigidTransform>& poses,
                                      const std::vector<size_t>& excluded = {});

}  // namespace hullmap
