// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "reconstruction/advancing_front.h"
#include "reconstruction/scale_space.h"

namespace hullmap {

enum class ReconstructionMethod { AdvancingFront, ScaleSpace };

// "advancing-front", "scale-space": the names `hullmap mesh --method` takes.
std::string methodName(ReconstructionMethod method);

struct ReconstructionOptions {
  ReconstructionMethod method = ReconstructionMethod::AdvancingFront;
  // Advancing front only: the points jetSmoothed first; 0: not. The fused points'
  // errors are correlated over centimetres: on a 50 cm cube of the demo
  // dive's cloud (averaged to 3 mm), fitting each point's quadric to its
  // 24, 128 and 512 nearest gave meshes with 0.46, 0.55 and 0.69 of their
  // surface within 1 mm of the truth (the cloud itself: 0.45).
  int smooth_neighbours = 512;
  AdvancingFrontOptions advancing_front;
  ScaleSpaceOptions scale_space;
};

// The points as the chosen method wants them: for advancing front,
// jetSmoothed over smooth_neighbours (once for the whole cloud, so that a
// point is placed alike in every tile that meshes it); for scale space, as
// they are (it smooths by itself).
std::vector<Eigen::Vector3f> smoothForReconstruction(const std::vector<Eigen::Vector3f>& points,
                                                     const ReconstructionOptions& options);

// The surface over `points` (smoothed by smoothForReconstruction) by the
// chosen method, advancing front or scale space, both interpolating the
// points: triangles of indices into them. Runs on the calling thread
// alone, so that tiles can be meshed side by side.
std::vector<std::array<std::uint32_t, 3>> reconstructSurface(const std::vector<Eigen::Vector3f>& points, const ReconstructionOptions& options);

}  // namespace hullmap
