// SPDX-License-Identifier: GPL-3.0-or-later
#include "reconstruction/scale_space.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Scale_space_reconstruction_3/Alpha_shape_mesher.h>
#include <CGAL/Scale_space_reconstruction_3/Weighted_PCA_smoother.h>
#include <CGAL/Scale_space_surface_reconstruction_3.h>

#include <algorithm>
#include <set>

#include "core/reproducible_heap.h"

namespace hullmap {

std::vector<std::array<std::uint32_t, 3>> scaleSpaceSurface(const std::vector<Eigen::Vector3f>& points,
                                                            const ScaleSpaceOptions& options) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Reconstruction = CGAL::Scale_space_surface_reconstruction_3<Kernel>;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  if (points.size() <= static_cast<size_t>(options.neighbours)) return triangles;

  std::vector<Kernel::Point_3> cgal_points;
  cgal_points.reserve(points.size());
  for (const Eigen::Vector3f& p : points) cgal_points.emplace_back(p.x(), p.y(), p.z());
  {
    // A heap of its own, started afresh, so that nothing ordered by
    // pointer inside CGAL depends on what the thread did before
    // (core/reproducible_heap.h).
    const ReproducibleHeapScope heap;
    Reconstruction reconstruction(cgal_points.begin(), cgal_points.end());
    // The smoother draws its samples from a generator seeded with 0 (the
    // same points give the same surface) and estimates its neighbourhood's
    // radius from the points on its first step; the alpha shape takes it.
    CGAL::Scale_space_reconstruction_3::Weighted_PCA_smoother<Kernel> smoother(
        static_cast<unsigned int>(options.neighbours));
    reconstruction.increase_scale(static_cast<std::size_t>(options.iterations), smoother);
    const double squared_radius =
        options.alpha_radius_m > 0 ? options.alpha_radius_m * options.alpha_radius_m : smoother.squared_radius();
    reconstruction.reconstruct_surface(CGAL::Scale_space_reconstruction_3::Alpha_shape_mesher<Kernel>(squared_radius));
    // A sheet thinner than the alpha ball is the boundary of the alpha shape
    // on both of its sides: each triangle comes twice, once each way round.
    // The first is kept.
    std::set<std::array<std::uint32_t, 3>> seen;
    for (auto facet = reconstruction.facets_begin(); facet != reconstruction.facets_end(); ++facet) {
      const std::array<std::uint32_t, 3> triangle = {static_cast<std::uint32_t>((*facet)[0]),
                                                     static_cast<std::uint32_t>((*facet)[1]),
                                                     static_cast<std::uint32_t>((*facet)[2])};
      std::array<std::uint32_t, 3> key = triangle;
      std::sort(key.begin(), key.end());
      if (seen.insert(key).second) {
        const ReproducibleHeapScope::Pause pause;  // the triangles outlive the heap
        triangles.push_back(triangle);
      }
    }
  }
  return triangles;
}

}  // namespace hullmap
