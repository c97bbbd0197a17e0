// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>

#include "core/huge_pages.h"

namespace hullmap {

// An uninitialised array of megabytes (the matcher's cost and path
// volumes and its sweeps' checkpoints) on huge pages (core/huge_pages.h).
template <typename T>
class LargeBuffer {
 public:
  explicit LargeBuffer(size_t count) : data_(static_cast<T*>(allocateOnHugePages(count * sizeof(T)))) {}
  T* get() { return data_.get(); }
  const T* get() const { return data_.get(); }
  T& operator[](size_t i) { return data_.get()[i]; }
  const T& operator[](size_t i) const { return data_.get()[i]; }

 private:
  struct Free {
    void operator()(T* memory) const { std::free(memory); }
  };
  std::unique_ptr<T, Free> data_;
};

}  // namespace hullmap
