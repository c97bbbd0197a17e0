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
  // The residual above which a point's neighbourhood is halved
  // (jetSmoothed); 0: never. On the demo dive's fine-grey cloud the mesh's
  // F-score at 1 / 2 / 5 mm was 0.797 / 0.853 / 0.908 without, 0.779 /
  // 0.864 / 0.927 with 0.3 mm, 0.790 / 0.866 / 0.927 with 0.5 mm, 0.805 /
  // 0.871 / 0.927 with 1 mm and 0.802 / 0.869 / 0.926 with 1.5 mm: below
  // 1 mm the plates' own noise halves their neighbourhoods too; at 1 mm
  // only the sea chest's grating and edges are fitted more closely.
  double smooth_max_residual_m = 0.001;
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
