// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "calibration/board_detection.h"
#include "calibration/port_calibration.h"
#include "core/atomic_file.h"

namespace hullmap::cli {

// How well a camera's detected corners cover its image, as a PNG: every
// corner a dot, and the cells of an 8 x 6 grid that hold none shaded red,
// since a lens' distortion (and a port's refraction) is worst in the
// corners and a calibration without corners there extrapolates.
// Returns the fraction of grid cells that hold at least one corner.
double writeCornerCoveragePng(const std::string& path, const std::vector<BoardView>& views, const ImageSize& size,
                              const std::string& title, ExistingFile existing);

// The mean length of the corners' reprojection errors in cells of 32 x 32
// px, as a heat map PNG (black where no corner fell). Returns their RMS.
double writeResidualMapPng(const std::string& path, const std::vector<CornerResidual>& residuals,
                           const ImageSize& size, const std::string& title, ExistingFile existing);

}  // namespace hullmap::cli
