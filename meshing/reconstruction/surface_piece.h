// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace hullmap {

// A surface interpolating a set of points: one vertex per point, in the
// points' order, where the method placed it (smoothed or as it was), and
// triangles of indices into them.
struct SurfacePiece {
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

}  // namespace hullmap
