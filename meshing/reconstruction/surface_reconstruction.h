// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "reconstruction/advancing_front.h"
#include "reconstruction/scale_space.h"
#include "reconstruction/surface_piece.h"

namespace hullmap {

enum class ReconstructionMethod { AdvancingFront, ScaleSpace };

// "advancing-front", "scale-space": the names `hullmap mesh --method` takes.
std::string methodName(ReconstructionMethod method);

struct ReconstructionOptions {
  ReconstructionMethod method = ReconstructionMethod::AdvancingFront;
  int smooth_neighbours = 24;  // advancing front only: jetSmooth first; 0: none
  AdvancingFrontOptions advancing_front;
  ScaleSpaceOptions scale_space;
};

// The surface over `points` by the chosen method: advancing front over the
// jet-smoothed points, or scale space (which smooths by itself and
// interpolates the points as they are). Runs on the calling thread alone,
// so that tiles can be meshed side by side.
SurfacePiece reconstructSurface(const std::vector<Eigen::Vector3f>& points, const ReconstructionOptions& options);

}  // namespace hullmap
