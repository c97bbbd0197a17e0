// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

namespace hullmap::cli {

struct ChildRun {
  int exit_code = -1;  // -1: killed by a signal
  double seconds = 0;  // wall clock
  double peak_memory_gb = 0;  // the child's largest resident set (wait4's ru_maxrss)
};

// Runs a program (argv[0] a path) as a process of its own, its standard
// output into `stdout_path` and its standard error on ours, and waits for
// it: each method of a benchmark measured alone, memory included.
// RuntimeFailure if it cannot be started.
ChildRun runChild(const std::vector<std::string>& argv, const std::string& stdout_path);

}  // namespace hullmap::cli
