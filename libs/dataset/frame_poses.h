// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "dataset/loaded_dive.h"

namespace hullmap {

// Each frame's world_from_camera (left camera) from a TUM file: the pose
// whose time is within 1 ms of the frame's. InputError naming the file:
// one it cannot read, frames without a pose (the first ten listed), a
// pose that is not finite.
std::vector<RigidTransform> framePoses(const LoadedDive& loaded, const std::string& tum_path);

}  // namespace hullmap
