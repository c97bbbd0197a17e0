// SPDX-License-Identifier: GPL-3.0-or-later
#include "reconstruction/advancing_front.h"

#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <boost/iterator/function_output_iterator.hpp>
#include <cmath>

#include "core/reproducible_heap.h"

namespace hullmap {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

// The priority CGAL grows the front by: its own (the radius of the
// smallest Delaunay sphere through the triangle, smaller first), except
// that a triangle whose perimeter exceeds the bound is never taken.
struct BoundedPerimeter {
  double bound;

  template <typename AdvancingFront, typename CellHandle>
  double operator()(const AdvancingFront& front, CellHandle& cell, const int& facet_index) const {
    if (bound > 0) {
      // The facet opposite vertex `facet_index` of the cell has the other three.
      double perimeter = 0;
      for (int edge = 1; edge <= 3; ++edge) {
        const Point& a = cell->vertex((facet_index + edge) % 4)->point();
        const Point& b = cell->vertex((facet_index + edge % 3 + 1) % 4)->point();
        perimeter += std::sqrt(CGAL::squared_distance(a, b));
        if (perimeter > bound) return front.infinity();
      }
    }
    return front.smallest_radius_delaunay_sphere(cell, facet_index);
  }
};

}  // namespace

std::vector<std::array<std::uint32_t, 3>> advancingFrontSurface(const std::vector<Eigen::Vector3f>& points,
                                                                const AdvancingFrontOptions& options) {
  std::vector<Point> cgal_points;
  cgal_points.reserve(points.size());
  for (const Eigen::Vector3f& p : points) cgal_points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::array<std::uint32_t, 3>> triangles;
  if (cgal_points.size() >= 3) {
    // The front keeps its candidates ordered by pointer where their
    // priorities tie: on a heap of its own, started afresh, the surface
    // is the same whatever the thread did before (core/reproducible_heap.h).
    const ReproducibleHeapScope heap;
    auto keep = [&triangles](const std::array<std::size_t, 3>& facet) {
      const ReproducibleHeapScope::Pause pause;  // the triangles outlive the heap
      triangles.push_back({static_cast<std::uint32_t>(facet[0]), static_cast<std::uint32_t>(facet[1]),
                           static_cast<std::uint32_t>(facet[2])});
    };
    CGAL::advancing_front_surface_reconstruction(cgal_points.begin(), cgal_points.end(),
                                                 boost::make_function_output_iterator(keep),
                                                 BoundedPerimeter{options.max_perimeter_m}, options.radius_ratio_bound,
                                                 options.beta);
  }
  return triangles;
}

}  // namespace hullmap
