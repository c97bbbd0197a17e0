// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstddef>

namespace hullmap {

// Uninitialised memory for arrays of megabytes, aligned to 2 MiB and, on
// Linux, backed by huge pages where the kernel grants them (madvise; the
// distribution's default, "madvise", grants them only where asked): its
// whole 2 MiB pages, the tail on small ones. The kernel still clears every
// fresh page (about 1.4 ms per MB on a virtual machine of this project's
// kind), but takes one fault per 2 MiB instead of 512: a one-pair stereo
// run in air spent 0.22 s of system time instead of 0.35 s. Throws
// std::bad_alloc; release it with std::free.
void* allocateOnHugePages(size_t bytes);

}  // namespace hullmap
