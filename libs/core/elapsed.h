// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <chrono>

namespace hullmap {

// Seconds of wall-clock time since `start`, for the timings the commands report.
inline double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace hullmap
