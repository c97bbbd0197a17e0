// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>

namespace hullmap {

// Uninitialised memory for arrays of megabytes, aligned to 2 MiB and, on
// Linux, backed by huge pages where the kernel grants them (madvise; the
// distribution's default, "madvise", grants them only where asked).
// Touching fresh memory the first time costs a page fault per page, and
// on a virtual machine of this project's kind a fault per 4 KiB page cost
// about 1.4 ms per MB, more than the work done on many of these arrays:
// with 2 MiB pages a fault per 2 MiB. Throws std::bad_alloc; release it
// with std::free.
void* allocateOnHugePages(size_t bytes);

}  // namespace hullmap
