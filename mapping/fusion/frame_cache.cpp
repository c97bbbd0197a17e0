// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/frame_cache.h"

namespace hullmap {

FrameCache::FrameCache(const DiveFrames& dive, int normal_radius_px, size_t frames_kept)
    : dive_(dive), normal_radius_px_(normal_radius_px), frames_kept_(frames_kept) {}

std::shared_ptr<const FusionFrame> FrameCache::get(size_t k) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto found = loaded_.find(k);
    if (found != loaded_.end()) {
      found->second.last_used = ++clock_;
      return found->second.frame;
    }
  }
  auto frame = std::make_shared<FusionFrame>(dive_.complete(k));
  smoothDepthForNormals(*frame, normal_radius_px_);
  const std::lock_guard<std::mutex> lock(mutex_);
  // Another thread may have loaded it meanwhile: the frames are alike,
  // the first one stays.
  Entry& entry = loaded_.emplace(k, Entry{std::move(frame), 0}).first->second;
  entry.last_used = ++clock_;
  std::shared_ptr<const FusionFrame> wanted = entry.frame;
  // Over the bound, the frames no tile holds (the cache's is their only
  // reference) go, unused longest first.
  while (loaded_.size() > frames_kept_) {
    auto oldest = loaded_.end();
    for (auto it = loaded_.begin(); it != loaded_.end(); ++it) {
      if (it->second.frame.use_count() > 1) continue;
      if (oldest == loaded_.end() || it->second.last_used < oldest->second.last_used) oldest = it;
    }
    if (oldest == loaded_.end()) break;
    loaded_.erase(oldest);
  }
  return wanted;
}

}  // namespace hullmap
