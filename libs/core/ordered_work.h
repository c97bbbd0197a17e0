// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <optional>
#include <vector>

#include "core/error.h"

namespace hullmap {

// Items 0 to count - 1 handed out in order to threads that work on them
// side by side, their results delivered in order, so that what the
// results are written to comes out the same on any number of threads. A
// result finished early waits for those before it; no item is handed out
// more than `window` ahead of the next to deliver, so that at most that
// many finished results wait in memory. After a failure no item is handed
// out any more, and the first failure in the items' order is the one
// rethrown, whichever thread met it first.
template <class Result>
class OrderedWork {
 public:
  OrderedWork(size_t count, size_t window) : waiting_(count), failures_(count), window_(window > 0 ? window : 1) {}

  // The next item to work on; nullopt once every item is handed out or
  // one has failed. Waits while `window` items are ahead of the next to
  // deliver: that one is in another thread's hands (items go out in
  // order), so the wait ends.
  std::optional<size_t> take() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return failed_ || next_to_take_ < next_to_deliver_ + window_; });
    if (failed_ || next_to_take_ == waiting_.size()) return std::nullopt;
    return next_to_take_++;
  }

  // Hands in item's result, and delivers every result now next in order,
  // one at a time, by deliver(result) on the calling thread; a failure
  // of deliver counts as that item's.
  template <class Deliver>
  void finish(size_t item, Result result, Deliver&& deliver) {
    const std::lock_guard<std::mutex> lock(mutex_);
    waiting_[item] = std::move(result);
    while (!failed_ && next_to_deliver_ < waiting_.size() && waiting_[next_to_deliver_]) {
      try {
        deliver(*waiting_[next_to_deliver_]);
      } catch (...) {
        failures_[next_to_deliver_] = std::current_exception();
        failed_ = true;
        break;
      }
      waiting_[next_to_deliver_].reset();
      ++next_to_deliver_;
    }
    changed_.notify_all();
  }

  // Item failed (call from its catch block): no more items are handed out.
  void fail(size_t item, std::exception_ptr failure) {
    const std::lock_guard<std::mutex> lock(mutex_);
    failures_[item] = std::move(failure);
    failed_ = true;
    changed_.notify_all();
  }

  // Once every thread has stopped: the first failure in the items' order, if any.
  void rethrowFirstFailure() const { rethrowFirst(failures_); }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::optional<Result>> waiting_;
  std::vector<std::exception_ptr> failures_;
  const size_t window_;
  size_t next_to_take_ = 0, next_to_deliver_ = 0;
  bool failed_ = false;
};

}  // namespace hullmap
