// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "dataset/triangle_mesh.h"

namespace hullmap {

// Distances from points to a mesh's surface (the nearest point on any of
// its triangles, not its nearest vertex: a ground truth sampled every
// 0.5 mm would otherwise add up to 0.35 mm to every distance), through
// CGAL's AABB tree, queried on every core. A mesh without faces (a point
// cloud) stands for the surface its points sample: the distance is then to
// the nearest point, through CGAL's k-d tree.
class SurfaceDistance {
 public:
  explicit SurfaceDistance(const TriangleMesh& mesh);
  ~SurfaceDistance();
  SurfaceDistance(const SurfaceDistance&) = delete;
  SurfaceDistance& operator=(const SurfaceDistance&) = delete;

  std::vector<float> distances(const std::vector<Eigen::Vector3f>& points) const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace hullmap
