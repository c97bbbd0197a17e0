// SPDX-License-Identifier: GPL-3.0-or-later
#include "reconstruction/point_smoothing.h"

#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Simple_cartesian.h>
#include <algorithm>

namespace hullmap {

void jetSmooth(std::vector<Eigen::Vector3f>& points, const std::vector<std::uint32_t>& which, int neighbours) {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Point = Kernel::Point_3;
  using Search = CGAL::Orthogonal_k_neighbor_search<CGAL::Search_traits_3<Kernel>>;
  using JetFitting = CGAL::Monge_via_jet_fitting<Kernel>;
  constexpr int kDegree = 2;  // of the fitted surface and of its Monge form, as jet_smooth_point_set's defaults
  if (neighbours <= 0) return;
  neighbours = std::max(neighbours, 6);  // a quadric needs 6 points, as jet_smooth_point_set takes at least
  if (static_cast<int>(points.size()) <= neighbours) return;
  std::vector<Point> cloud;
  cloud.reserve(points.size());
  for (const Eigen::Vector3f& p : points) cloud.emplace_back(p.x(), p.y(), p.z());
  const Search::Tree tree(cloud.begin(), cloud.end());
  std::vector<Point> neighbourhood;
  std::vector<Eigen::Vector3f> moved;
  moved.reserve(which.size());
  for (std::uint32_t index : which) {
    neighbourhood.clear();
    // Nearest first: the jet is fitted about the first point, the query itself.
    const Search search(tree, cloud[index], static_cast<unsigned int>(neighbours));
    for (const auto& [point, squared_distance] : search) neighbourhood.push_back(point);
    JetFitting fitting;
    const Point origin = fitting(neighbourhood.begin(), neighbourhood.end(), kDegree, kDegree).origin();
    moved.emplace_back(static_cast<float>(origin.x()), static_cast<float>(origin.y()), static_cast<float>(origin.z()));
  }
  // Written after every fit: each fit sees the points as they were.
  for (size_t k = 0; k < which.size(); ++k) points[which[k]] = moved[k];
}

}  // namespace hullmap
