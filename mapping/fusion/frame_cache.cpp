// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/frame_cache.h"

#include <chrono>
#include <exception>

namespace hullmap {

FrameCache::FrameCache(const DiveFrames& dive, int normal_radius_px, size_t frames_kept)
    : dive_(dive), normal_radius_px_(normal_radius_px), frames_kept_(frames_kept) {}

std::shared_ptr<const FusionFrame> FrameCache::get(size_t k) {
  std::promise<std::shared_ptr<const FusionFrame>> loading;
  Loading frame;
  bool load = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto [found, added] = loaded_.try_emplace(k);
    found->second.last_used = ++clock_;
    if (added) {
      found->second.frame = loading.get_future().share();
      load = true;
      evict();
    }
    frame = found->second.frame;
  }
  if (load) {
    try {
      auto complete = std::make_shared<FusionFrame>(dive_.complete(k));
      smoothDepthForNormals(*complete, normal_radius_px_);
      loading.set_value(std::move(complete));
    } catch (...) {
      loading.set_exception(std::current_exception());
    }
  }
  return frame.get();
}

void FrameCache::evict() {
  while (loaded_.size() > frames_kept_) {
    auto oldest = loaded_.end();
    for (auto it = loaded_.begin(); it != loaded_.end(); ++it) {
      const Loading& frame = it->second.frame;
      // A frame still loading stays, and one a tile holds (the cache's is
      // not its only reference); one that failed to load may go.
      if (frame.wait_for(std::chrono::seconds(0)) != std::future_status::ready) continue;
      try {
        if (frame.get().use_count() > 1) continue;
      } catch (...) {
      }
      if (oldest == loaded_.end() || it->second.last_used < oldest->second.last_used) oldest = it;
    }
    if (oldest == loaded_.end()) return;
    loaded_.erase(oldest);
  }
}

}  // namespace hullmap
