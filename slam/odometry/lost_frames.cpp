// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/lost_frames.h"

namespace hullmap {

void interpolateLostFrames(const std::vector<double>& timestamps_s, const std::vector<int>& segments,
                           std::vector<TrackingStatus>& statuses, std::vector<RigidTransform>& poses) {
  const size_t frames = statuses.size();
  size_t k = 0;
  while (k < frames) {
    if (statuses[k] != TrackingStatus::kLost) {
      ++k;
      continue;
    }
    size_t end = k;  // one past the run of lost frames
    while (end < frames && statuses[end] == TrackingStatus::kLost) ++end;
    const bool bounded = k > 0 && end < frames && segments[k - 1] == segments[end];
    if (bounded) {
      const RigidTransform& before = poses[k - 1];
      const RigidTransform& after = poses[end];
      const double span = timestamps_s[end] - timestamps_s[k - 1];
      for (size_t i = k; i < end; ++i) {
        const double t = span > 0 ? (timestamps_s[i] - timestamps_s[k - 1]) / span : 0.5;
        poses[i].rotation = before.rotation.slerp(t, after.rotation).normalized();
        poses[i].translation = (1 - t) * before.translation + t * after.translation;
        statuses[i] = TrackingStatus::kInterpolated;
      }
    }
    k = end;
  }
}

}  // namespace hullmap
