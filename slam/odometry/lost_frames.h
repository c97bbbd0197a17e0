// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "odometry/visual_odometry.h"

namespace hullmap {

// Poses for the lost frames that tracking found its way back from: a run
// of lost frames between two measured ones of the same segment (so that
// the frame after the run was measured against the keyframe before it) is
// interpolated in time between those two, the position linearly and the
// rotation by slerp, and marked interpolated. Where the images could not
// follow (a jump, a blurred or bare stretch), the rig still went from the
// one pose to the other; the constant-velocity guess that tracking made
// at the time, from before the run only, is kept where nothing measured
// follows in the segment. `timestamps_s`, `statuses`, `segments` and
// `poses` have one entry per frame; statuses and poses are updated.
void interpolateLostFrames(const std::vector<double>& timestamps_s, const std::vector<int>& segments,
                           std::vector<TrackingStatus>& statuses, std::vector<RigidTransform>& poses);

}  // namespace hullmap
