// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <map>
#include <memory>
#include <mutex>

#include "fusion/dive_frames.h"

namespace hullmap {

// The frames of a dive that the tiles being fused need, loaded once and
// shared between the threads that fuse tiles side by side. Neighbouring
// tiles share most of their frames, so frames stay loaded between tiles,
// up to `frames_kept` beyond those in use; the frame unused longest goes
// first. A frame is loaded complete (FusionFrame::complete) and its depth
// smoothed for normals.
class FrameCache {
 public:
  FrameCache(const DiveFrames& dive, int normal_radius_px, size_t frames_kept);

  // Frame k, loaded if it is not (on the calling thread, outside the
  // lock, so that threads load side by side). InputError as DiveFrames.
  std::shared_ptr<const FusionFrame> get(size_t k);

 private:
  const DiveFrames& dive_;
  const int normal_radius_px_;
  const size_t frames_kept_;
  std::mutex mutex_;
  struct Entry {
    std::shared_ptr<const FusionFrame> frame;
    long last_used = 0;
  };
  std::map<size_t, Entry> loaded_;
  long clock_ = 0;
};

}  // namespace hullmap
