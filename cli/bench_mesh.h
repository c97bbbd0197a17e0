// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <CLI/CLI.hpp>

namespace hullmap::cli {

// `hullmap bench mesh`.
void addBenchMeshCommand(CLI::App& bench);

}  // namespace hullmap::cli
