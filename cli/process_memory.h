// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

namespace hullmap::cli {

// How the program's memory is handed out, set once at its start. A
// command's steps allocate and free images and arrays of megabytes one
// after another, and every page the kernel hands out fresh costs a fault
// (about 1.4 ms per MB on a virtual machine of this project's kind, a
// third of a one-pair stereo run's time before this): so freed memory is
// kept for the next allocation rather than given back to the kernel at
// once, and images of 2 MB or more lie on huge pages (core/huge_pages.h).
void prepareProcessMemory();

// The largest resident set the process has had so far (getrusage), bytes.
double peakResidentBytes();

}  // namespace hullmap::cli
