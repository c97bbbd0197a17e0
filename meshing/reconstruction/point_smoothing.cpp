// SPDX-License-Identifier: GPL-3.0-or-later
#include "reconstruction/point_smoothing.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/jet_smooth_point_set.h>

namespace hullmap {

void jetSmooth(std::vector<Eigen::Vector3f>& points, int neighbours) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  if (neighbours < 3 || static_cast<int>(points.size()) <= neighbours) return;
  std::vector<Kernel::Point_3> cgal_points;
  cgal_points.reserve(points.size());
  for (const Eigen::Vector3f& p : points) cgal_points.emplace_back(p.x(), p.y(), p.z());
  CGAL::jet_smooth_point_set<CGAL::Sequential_tag>(cgal_points, static_cast<unsigned int>(neighbours));
  for (size_t i = 0; i < points.size(); ++i) {
    points[i] = Eigen::Vector3f(static_cast<float>(cgal_points[i].x()), static_cast<float>(cgal_points[i].y()),
                                static_cast<float>(cgal_points[i].z()));
  }
}

}  // namespace hullmap
