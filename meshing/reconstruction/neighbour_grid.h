// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/voxel_key.h"

namespace hullmap {

// Exact k-nearest-neighbour queries on a point cloud through a uniform
// grid of cubes. The points of a scanned surface fill a thin sheet, so a
// grid whose cubes are a fraction of the neighbourhood's radius holds them
// with few empty cubes to visit; a query visits shells of cubes round its
// own, nearest first, and stops once every point closer than its k-th
// nearest is certainly among those visited.
class NeighbourGrid {
 public:
  // `points` must outlive the grid. The cubes' side is chosen from the
  // cloud's spread over a sheet so that k nearest span about
  // kShellsPerQuery shells.
  NeighbourGrid(const std::vector<Eigen::Vector3f>& points, int k);

  // A point found: its squared distance to the query and its index.
  using Neighbour = std::pair<float, std::uint32_t>;

  // The min(k, size) points nearest `query` (ties by index), in no
  // particular order, into `candidates`, which holds every point of the
  // shells seen while searching (so that each thread's queries reuse
  // their own).
  void nearest(const Eigen::Vector3f& query, int k, std::vector<Neighbour>& candidates) const;

  double cubeSide() const { return cube_m_; }

 private:
  const std::vector<Eigen::Vector3f>& points_;
  double cube_m_ = 1;
  std::vector<std::uint32_t> order_;  // the points' indices grouped by cube
  std::unordered_map<VoxelKey, std::pair<std::uint32_t, std::uint32_t>, VoxelKeyHash> cubes_;  // [begin, end) in order_
  VoxelKey low_, high_;  // the occupied cubes' bounds
};

}  // namespace hullmap
