// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/voxel_key.h"

namespace hullmap {

// Exact k-nearest-neighbour queries on a point cloud through a uniform
// grid of cubes. The points of a scanned surface fill a thin sheet, so a
// grid whose cubes are about the neighbourhood's radius holds them with few
// empty cubes to visit. A single query visits shells of cubes round its
// own, nearest first, and stops once every point closer than its k-th
// nearest is certainly among those visited. The neighbours of every point
// of the cloud are found a cube of points at a time, from the points of
// the 27 cubes round each.
class NeighbourGrid {
 public:
  // What the cubes are sized for: single queries anywhere (cubes of about
  // a 2.5th of the k nearest's radius, visited shell by shell), or every
  // point of the cloud at once (cubes a little wider than that radius, so
  // that the 27 round a point nearly always hold its k nearest).
  enum class Queries { kSingle, kEveryPoint };

  // `points` must outlive the grid. The cubes' side is chosen from the
  // cloud's spread over a sheet and `k`.
  NeighbourGrid(const std::vector<Eigen::Vector3f>& points, int k, Queries queries = Queries::kSingle);

  // A point found: its squared distance to the query and its index.
  using Neighbour = std::pair<float, std::uint32_t>;

  // The min(k, size) points nearest `query` (ties by index), in no
  // particular order, into `candidates`, which holds every point of the
  // shells seen while searching (so that each thread's queries reuse
  // their own).
  void nearest(const Eigen::Vector3f& query, int k, std::vector<Neighbour>& candidates) const;

  // For every point of the cloud, its min(k, size - 1) nearest other
  // points, nearest first (ties by index): visit(point, nearest), called
  // from every core at once (OpenMP), each point once, in no particular
  // order. The same neighbours as k + 1 single queries would find: on
  // 845,000 points of the demo dive's fused cloud, k = 25, on one core,
  // 2.5 us a point, against 4.6 us for PCL's k-d tree (sorted) and 13.7 us
  // for single queries of this grid.
  using Visit = std::function<void(std::uint32_t point, const std::vector<Neighbour>& nearest)>;
  void forEachPointsNearest(int k, const Visit& visit) const;

  double cubeSide() const { return cube_m_; }

  // The squared distance every search ranks by, summed in one fixed order
  // (the batch computes it on the coordinates apart, and must round alike).
  static float squaredDistance(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    const float x = a.x() - b.x(), y = a.y() - b.y(), z = a.z() - b.z();
    return x * x + y * y + z * z;
  }

 private:
  const std::vector<Eigen::Vector3f>& points_;
  double cube_m_ = 1;
  std::vector<std::uint32_t> order_;  // the points' indices grouped by cube
  std::unordered_map<VoxelKey, std::pair<std::uint32_t, std::uint32_t>, VoxelKeyHash> cubes_;  // [begin, end) in order_
  VoxelKey low_, high_;  // the occupied cubes' bounds
};

}  // namespace hullmap
