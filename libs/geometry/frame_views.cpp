// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/frame_views.h"

#include <algorithm>

namespace hullmap {

std::vector<FrameView> frameViews(const LoadedDive& dive, const std::vector<RigidTransform>& poses,
                                  const std::vector<size_t>& excluded) {
  const LoadedDive::FrameRigs rigs = dive.frameRigs();
  std::vector<FrameView> views;
  for (size_t k = 0; k < poses.size(); ++k) {
    if (std::binary_search(excluded.begin(), excluded.end(), k)) continue;
    // The cameras of the rig that frame k shares with its run of alike water.
    const std::shared_ptr<const StereoRig>& rig = rigs.rig_of[k];
    const RigidTransform world_from_right = poses[k] * rig->right_from_left.inverse();
    views.push_back({k, true, std::shared_ptr<const RefractiveCamera>(rig, &rig->left), poses[k], poses[k].inverse()});
    views.push_back({k, false, std::shared_ptr<const RefractiveCamera>(rig, &rig->right), world_from_right,
                     world_from_right.inverse()});
  }
  return views;
}

}  // namespace hullmap
