// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>


namespace hullmap {

struct ScaleSpaceOptions {
  // CGAL's defaults: four smoothing steps, each projecting every point
  // onto the plane of its 12 nearest neighbours (weighted PCA).
  int iterations = 4;
  int neighbours = 12;
  // The alpha shape's radius, from the smoothed points' spacing: 0 takes
  // CGAL's estimate from them.
  double alpha_radius_m = 0;
};

// CGAL's scale-space surface reconstruction (Digne, Morel, Souzani and
// Lartigue, "Scale space meshing of raw data point sets", 2011): the points
// are smoothed at a coarse scale, the alpha shape of the smoothed points
// gives the triangles, and the triangles are taken back to the points
// themselves, so the surface interpolates them. Open surfaces keep their
// boundaries. Returns triangles of indices into `points`.
std::vector<std::array<std::uint32_t, 3>> scaleSpaceSurface(const std::vector<Eigen::Vector3f>& points, const ScaleSpaceOptions& options);

}  // namespace hullmap
