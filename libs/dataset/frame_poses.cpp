// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/frame_poses.h"

#include <algorithm>
#include <cmath>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/trajectory.h"

namespace hullmap {
namespace {

// A pose belongs to a frame when their times differ by less than this: a
// tenth of the time between frames at 100 frames a second.
constexpr double kPoseTimeTolerance = 1e-3;

}  // namespace

std::vector<RigidTransform> framePoses(const LoadedDive& loaded, const std::string& path) {
  const std::vector<StampedPose> poses = parseTum(readFile(path), path);
  std::vector<RigidTransform> world_from_camera;
  std::string missing;
  size_t missing_count = 0;
  for (size_t k = 0; k < loaded.dive.frames.size(); ++k) {
    const double t = loaded.dive.frames[k].timestamp_s;
    const auto after = std::lower_bound(poses.begin(), poses.end(), t,
                                        [](const StampedPose& pose, double time) { return pose.timestamp_s < time; });
    const StampedPose* nearest = nullptr;
    for (auto candidate : {after, after == poses.begin() ? after : after - 1}) {
      if (candidate == poses.end()) continue;
      if (!nearest || std::abs(candidate->timestamp_s - t) < std::abs(nearest->timestamp_s - t)) nearest = &*candidate;
    }
    if (!nearest || std::abs(nearest->timestamp_s - t) > kPoseTimeTolerance) {
      if (missing_count++ < 10) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
      continue;
    }
    const RigidTransform& pose = nearest->world_from_camera;
    if (!pose.translation.allFinite() || !pose.rotation.coeffs().allFinite()) {
      throw InputError(path + ": the pose of frame " + std::to_string(k) + " is not finite");
    }
    world_from_camera.push_back(pose);
  }
  if (missing_count > 0) {
    throw InputError(path + ": no pose within 1 ms of " + std::to_string(missing_count) + " of the dive's " +
                     std::to_string(loaded.dive.frames.size()) + " frames (frames " + missing +
                     (missing_count > 10 ? ", ..." : "") + ")");
  }
  return world_from_camera;
}

}  // namespace hullmap
