// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <vector>

namespace hullmap {

// Every point moved onto the quadric fitted to its `neighbours` nearest
// among the points as they were (a jet fit, Cazals and Pouget 2005, as
// CGAL's jet_smooth_point_set does), on every core; `neighbours` 0: the
// points as they are. With `max_residual_m` above 0, a point whose
// quadric leaves its neighbours further off than that (rms) is fitted
// again to its nearest half, and so on while 36 or more remain (from 512:
// 256, 128, 64): a scale chosen per point, smaller where the hull is not
// smooth at the neighbourhood's scale.
// Advancing front interpolates its points: on a fused cloud a millimetre
// thick it would spend most of its time (and its triangles) on the noise,
// growing and abandoning fronts through it; on the smoothed cloud it
// follows the surface. A quadric keeps the bilge's curvature, where a
// plane fit would flatten it.
std::vector<Eigen::Vector3f> jetSmoothed(const std::vector<Eigen::Vector3f>& points, int neighbours,
                                         double max_residual_m);

}  // namespace hullmap
