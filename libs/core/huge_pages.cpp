// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/huge_pages.h"

#include <cstdlib>
#include <new>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hullmap {

void* allocateOnHugePages(size_t bytes) {
  constexpr size_t kHugePage = size_t{2} << 20, kPage = size_t{4} << 10;
  void* memory = nullptr;
  if (posix_memalign(&memory, kHugePage, bytes == 0 ? 1 : bytes) != 0) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  // Advice only: without it the memory works the same. Not rounded up to
  // whole huge pages: the kernel backs the whole ones with huge pages and
  // the tail with small ones, and clears only what is used (a 2.9 MB image
  // rounded up to 4 MB had the kernel clear 40 % more).
  madvise(memory, (bytes + kPage - 1) / kPage * kPage, MADV_HUGEPAGE);
#endif
  return memory;
}

}  // namespace hullmap
