// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <future>
#include <map>
#include <memory>
#include <mutex>

#include "fusion/dive_frames.h"

namespace hullmap {

// The frames of a dive that the tiles being fused need, loaded once and
// shared between the threads that fuse tiles side by side. Neighbouring
// tiles share most of their frames, so frames stay loaded between tiles:
// at most `frames_kept` in all, more only while the tiles being fused hold
// more; the frame unused longest goes first. A frame is loaded complete
// (DiveFrames::complete) and its depth smoothed for normals.
class FrameCache {
 public:
  FrameCache(const DiveFrames& dive, int normal_radius_px, size_t frames_kept);

  // Frame k, loaded if it is not: by the first thread that asks, outside
  // the lock (so that threads load different frames side by side), while
  // others that ask for it meanwhile wait for that load. InputError as
  // DiveFrames, for every thread that asks.
  std::shared_ptr<const FusionFrame> get(size_t k);

 private:
  using Loading = std::shared_future<std::shared_ptr<const FusionFrame>>;
  struct Entry {
    Loading frame;
    long last_used = 0;
  };
  // Drops the loaded frames no tile holds beyond frames_kept_, unused longest first.
  void evict();

  const DiveFrames& dive_;
  const int normal_radius_px_;
  const size_t frames_kept_;
  std::mutex mutex_;
  std::map<size_t, Entry> loaded_;
  long clock_ = 0;
};

}  // namespace hullmap
