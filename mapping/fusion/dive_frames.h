// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "dataset/loaded_dive.h"
#include "fusion/fusion_frame.h"

namespace hullmap {

// A dive's frames as the fusion stage reads them: each frame's pose from a
// TUM file (matched by timestamp, within 1 ms), one camera and table of
// rays for each run of frames in alike water, and its depth maps read
// when asked for.
class DiveFrames {
 public:
  // InputError naming the file and the problem, before any depth map is
  // read: a dive that `dive check` refuses, a pose file that cannot be
  // read, a frame without a pose, a pose that is not finite, a frame
  // without its depth or confidence map.
  DiveFrames(const std::string& dive, const std::string& depth_folder, const std::string& poses);

  size_t size() const { return poses_.size(); }
  // Frame k with its pose, camera, rays and depth map (InputError for a
  // depth map that cannot be read or has another size than the images).
  FusionFrame withDepth(size_t k) const;
  // ... and its confidence map and left image in colour.
  FusionFrame complete(size_t k) const;

 private:
  LoadedDive loaded_;
  std::string depth_folder_;
  std::vector<RigidTransform> poses_;
  std::vector<std::shared_ptr<const RefractiveCamera>> camera_of_;
  std::vector<std::shared_ptr<const PixelRays>> rays_of_;
};

}  // namespace hullmap
