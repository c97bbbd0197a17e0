// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace hullmap {

struct AdvancingFrontOptions {
  // No triangle with a perimeter above this: a hull seen from one side has
  // holes and edges where nothing was seen, which the front must not
  // bridge. 0: no bound.
  double max_perimeter_m = 0.012;
  // CGAL's defaults (Cohen-Steiner and Da, 2004): the largest ratio of a
  // candidate triangle's circumradius to its neighbour's, and the angle
  // (radians) beyond which a sharp fold is refused.
  double radius_ratio_bound = 5.0;
  double beta = 0.52;
};

// CGAL's advancing front surface reconstruction (Cohen-Steiner and Da,
// "A greedy Delaunay-based surface reconstruction algorithm", 2004): a
// surface interpolating the points, grown from the Delaunay triangulation's
// most plausible triangles, which keeps the boundaries of what was seen.
// Returns triangles of indices into `points`.
std::vector<std::array<std::uint32_t, 3>> advancingFrontSurface(const std::vector<Eigen::Vector3f>& points,
                                                                const AdvancingFrontOptions& options);

}  // namespace hullmap
