// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace hullmap {

// The points `which` (indices into `points`) each moved onto the quadric
// fitted to its `neighbours` nearest among all of `points` as they were
// (a jet fit, Cazals and Pouget 2005, as CGAL's jet_smooth_point_set
// does for every point), on the calling thread (tiles are smoothed side
// by side). A tile smooths only the points it meshes, from the wider
// margin round them: the margin's own points are smoothed by the tiles
// that mesh them.
// Advancing front interpolates its points: on a fused cloud a millimetre
// thick it would spend most of its time (and its triangles) on the noise,
// growing and abandoning fronts through it; on the smoothed cloud it
// follows the surface. A quadric keeps the bilge's curvature, where a
// plane fit would flatten it.
void jetSmooth(std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& which, int neighbours);

}  // namespace hullmap
