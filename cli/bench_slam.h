// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <CLI/CLI.hpp>

namespace hullmap::cli {

// `hullmap bench slam`.
void addBenchSlamCommand(CLI::App& bench);

}  // namespace hullmap::cli
