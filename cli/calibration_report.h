// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "calibration/board_detection.h"
#include "core/atomic_file.h"

namespace hullmap::cli {

// How well a camera's detected corners cover its image, as a PNG: every
// corner a dot, and the cells of an 8 x 6 grid that hold none shaded red,
// since a lens' distortion (and a port's refraction) is worst in the
// corners and a calibration without corners there extrapolates.
// Returns the fraction of grid cells that hold at least one corner.
double writeCornerCoveragePng(const std::string& path, const std::vector<BoardView>& views, const ImageSize& size,
                              const std::string& title, ExistingFile existing);

}  // namespace hullmap::cli
