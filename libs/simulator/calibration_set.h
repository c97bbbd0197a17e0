// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "simulator/simulate.h"

namespace hullmap {

// The `calibration` preset (see calibration_set.cpp).
SimulationReport simulateCalibrationSet(const SimulationOptions& options);

}  // namespace hullmap
