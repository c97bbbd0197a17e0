// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/surface_distance.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>

namespace hullmap {

// Inexact constructions suffice for distances, and Simple_cartesian's
// plain doubles are the fastest kernel for them.
struct SurfaceDistance::Tree {
  using Kernel = CGAL::Simple_cartesian<double>;
  using Triangle = Kernel::Triangle_3;
  using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
  using Aabb = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

  using PointSearch = CGAL::Orthogonal_k_neighbor_search<CGAL::Search_traits_3<Kernel>>;

  std::vector<Triangle> triangles;
  Aabb aabb;
  PointSearch::Tree points;  // for a mesh without faces (a cloud)
};

SurfaceDistance::SurfaceDistance(const TriangleMesh& mesh) : tree_(std::make_unique<Tree>()) {
  const auto point = [&](std::uint32_t v) {
    const Eigen::Vector3f& p = mesh.positions[v];
    return Tree::Kernel::Point_3(p.x(), p.y(), p.z());
  };
  if (mesh.faces.empty()) {
    for (std::uint32_t v = 0; v < mesh.positions.size(); ++v) tree_->points.insert(point(v));
    tree_->points.build();
    return;
  }
  tree_->triangles.reserve(mesh.faces.size());
  for (const auto& face : mesh.faces) {
    Tree::Triangle triangle(point(face[0]), point(face[1]), point(face[2]));
    if (!triangle.is_degenerate()) tree_->triangles.push_back(triangle);
  }
  tree_->aabb.insert(tree_->triangles.begin(), tree_->triangles.end());
  tree_->aabb.build();
  tree_->aabb.accelerate_distance_queries();
}

SurfaceDistance::~SurfaceDistance() = default;

std::vector<float> SurfaceDistance::distances(const std::vector<Eigen::Vector3f>& points) const {
  std::vector<float> result(points.size(), INFINITY);
  if (tree_->triangles.empty()) {
    if (tree_->points.empty()) return result;
#pragma omp parallel for schedule(dynamic, 4096)
    for (long i = 0; i < static_cast<long>(points.size()); ++i) {
      const Tree::PointSearch search(tree_->points, Tree::Kernel::Point_3(points[i].x(), points[i].y(), points[i].z()), 1);
      result[i] = static_cast<float>(std::sqrt(search.begin()->second));
    }
    return result;
  }
#pragma omp parallel for schedule(dynamic, 4096)
  for (long i = 0; i < static_cast<long>(points.size()); ++i) {
    const Tree::Kernel::Point_3 query(points[i].x(), points[i].y(), points[i].z());
    result[i] = static_cast<float>(std::sqrt(tree_->aabb.squared_distance(query)));
  }
  return result;
}

}  // namespace hullmap
