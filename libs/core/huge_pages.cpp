// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/huge_pages.h"

#include <cstdlib>
#include <new>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hullmap {

void* allocateOnHugePages(size_t bytes) {
  constexpr size_t kHugePage = size_t{2} << 20;
  const size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* memory = std::aligned_alloc(kHugePage, rounded == 0 ? kHugePage : rounded);
  if (!memory) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(memory, rounded, MADV_HUGEPAGE);  // advice only: without it the memory works the same
#endif
  return memory;
}

}  // namespace hullmap
