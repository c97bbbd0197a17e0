// SPDX-License-Identifier: GPL-3.0-or-later
#include "views/texture_views.h"

namespace hullmap {

std::vector<TextureView> textureViews(const LoadedDive& dive, const std::vector<RigidTransform>& poses) {
  const LoadedDive::FrameRigs rigs = dive.frameRigs();
  std::vector<TextureView> views;
  std::shared_ptr<const RefractiveCamera> left, right;
  for (size_t k = 0; k < poses.size(); ++k) {
    // One camera model for each run of frames in alike water.
    if (k == 0 || rigs.run_of[k] != rigs.run_of[k - 1]) {
      left = std::make_shared<const RefractiveCamera>(rigs.rig_of[k]->left);
      right = std::make_shared<const RefractiveCamera>(rigs.rig_of[k]->right);
    }
    const RigidTransform world_from_right = poses[k] * rigs.rig_of[k]->right_from_left.inverse();
    views.push_back({k, true, left, poses[k], poses[k].inverse()});
    views.push_back({k, false, right, world_from_right, world_from_right.inverse()});
  }
  return views;
}

}  // namespace hullmap
