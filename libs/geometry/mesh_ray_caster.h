// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "dataset/triangle_mesh.h"

namespace hullmap {

// Where rays first meet a triangle mesh: a bounding volume hierarchy of
// axis-aligned boxes over its faces (split at the median of the longest
// axis, a few faces a leaf), traversed nearest child first, and the
// Moller-Trumbore ray-triangle test (Moller and Trumbore 1997). The
// stages that ask which surface a pixel sees (image restoration,
// visibility) cast millions of rays a frame; the CGAL AABB tree would do
// the same but may not be used from libs/ (its headers belong to the
// meshing stage).
class MeshRayCaster {
 public:
  // A copy of the mesh's triangles is kept: the mesh need not outlive it.
  explicit MeshRayCaster(const TriangleMesh& mesh);

  struct Hit {
    float distance = 0;      // along the ray, in units of its direction's length
    std::uint32_t face = 0;  // in the mesh's faces
  };
  // The first face the ray origin + t direction (t > 0, up to
  // `max_distance`) meets, from either side; nullopt where it meets none.
  std::optional<Hit> firstHit(const Eigen::Vector3f& origin, const Eigen::Vector3f& direction,
                              float max_distance = std::numeric_limits<float>::infinity()) const;

  size_t faces() const { return triangles_.size(); }

 private:
  // A face's corner and its two edges from it, as the ray test takes them.
  struct Triangle {
    Eigen::Vector3f corner, edge1, edge2;
    std::uint32_t face;
  };
  // An inner node's children are nodes `first` and `first + 1`; a leaf's
  // faces are triangles_[first, first + count).
  struct Node {
    Eigen::Vector3f low, high;
    std::uint32_t first = 0;
    std::uint32_t count = 0;  // 0: an inner node
  };

  // The tree over every triangle (`centroids` the triangles', reordered with them).
  void build(std::vector<Eigen::Vector3f>& centroids);

  std::vector<Triangle> triangles_;
  std::vector<Node> nodes_;
};

}  // namespace hullmap
