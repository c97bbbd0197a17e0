// SPDX-License-Identifier: GPL-3.0-or-later
#include "reconstruction/neighbour_grid.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace hullmap {
namespace {

// The k nearest lie within about this many shells of cubes round the
// query's: more shells visit more (mostly empty) cubes, fewer gather more
// points beyond the k-th.
constexpr double kShellsPerQuery = 2.5;

// The points' density over their sheet (points per square metre), from how
// many cubes of side `cube_m` they occupy: a sheet through n cubes has an
// area of about n cube_m^2 (less where it runs obliquely through them,
// which only makes the cubes chosen from it a little larger).
double sheetDensity(const std::vector<Eigen::Vector3f>& points, double cube_m) {
  std::unordered_map<VoxelKey, int, VoxelKeyHash> occupied;
  for (const Eigen::Vector3f& p : points) occupied.emplace(voxelKeyOf(p, cube_m), 0);
  return static_cast<double>(points.size()) / (static_cast<double>(occupied.size()) * cube_m * cube_m);
}

}  // namespace

NeighbourGrid::NeighbourGrid(const std::vector<Eigen::Vector3f>& points, int k) : points_(points) {
  if (points.empty()) return;
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& p : points) box.extend(p);
  const double extent = std::max(static_cast<double>(box.sizes().maxCoeff()), 1e-6);
  const double count = static_cast<double>(points.size());
  const double wanted = std::clamp(static_cast<double>(k), 1.0, count);
  // A first guess of the k-neighbourhood's radius, as if the points spread
  // over a square as wide as the box, then the cubes from their measured
  // density.
  const double guess = std::max(extent * std::sqrt(wanted / count), 1e-6);
  const double radius = std::sqrt(wanted / (M_PI * sheetDensity(points, guess)));
  cube_m_ = std::max(radius / kShellsPerQuery, 1e-6);

  // Counting sort of the points by cube: each cube's points lie together.
  std::vector<VoxelKey> keys(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    keys[i] = voxelKeyOf(points[i], cube_m_);
    ++cubes_[keys[i]].second;
  }
  std::uint32_t offset = 0;
  for (auto& [key, range] : cubes_) {
    const std::uint32_t size = range.second;
    range = {offset, offset};
    offset += size;
  }
  order_.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) order_[cubes_[keys[i]].second++] = static_cast<std::uint32_t>(i);
  low_ = high_ = keys.front();
  for (const VoxelKey& key : keys) {
    low_ = {std::min(low_.x, key.x), std::min(low_.y, key.y), std::min(low_.z, key.z)};
    high_ = {std::max(high_.x, key.x), std::max(high_.y, key.y), std::max(high_.z, key.z)};
  }
}

void NeighbourGrid::nearest(const Eigen::Vector3f& query, int k, std::vector<Neighbour>& candidates) const {
  candidates.clear();
  if (points_.empty() || k <= 0) return;
  const size_t wanted = std::min(static_cast<size_t>(k), points_.size());
  const VoxelKey centre = voxelKeyOf(query, cube_m_);
  // Beyond this shell there are no occupied cubes.
  const std::int64_t last_shell =
      std::max({centre.x - low_.x, high_.x - centre.x, centre.y - low_.y, high_.y - centre.y, centre.z - low_.z,
                high_.z - centre.z, std::int64_t{0}});
  const auto visit = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto found = cubes_.find({x, y, z});
    if (found == cubes_.end()) return;
    for (std::uint32_t slot = found->second.first; slot < found->second.second; ++slot) {
      const std::uint32_t index = order_[slot];
      candidates.emplace_back((points_[index] - query).squaredNorm(), index);
    }
  };
  size_t cubes_visited = 0;
  for (std::int64_t shell = 0; shell <= last_shell; ++shell) {
    // Far from every point (a stray, or a query off the cloud) the shells
    // hold mostly empty cubes: once looking them up would cost more than
    // comparing with every point, that is the way to the same answer.
    const std::int64_t side = 2 * shell + 1;
    const size_t shell_cubes =
        shell == 0 ? 1 : static_cast<size_t>(side * side * side - (side - 2) * (side - 2) * (side - 2));
    if (shell > 0 && cubes_visited + shell_cubes > points_.size()) {
      candidates.clear();
      for (std::uint32_t index = 0; index < points_.size(); ++index) {
        candidates.emplace_back((points_[index] - query).squaredNorm(), index);
      }
      break;
    }
    cubes_visited += shell_cubes;
    // The cubes whose largest index offset from the centre is `shell`:
    // two full faces in z, and the rings between them.
    for (std::int64_t dx = -shell; dx <= shell; ++dx) {
      for (std::int64_t dy = -shell; dy <= shell; ++dy) {
        const bool inside = std::abs(dx) < shell && std::abs(dy) < shell;
        if (inside) {
          visit(centre.x + dx, centre.y + dy, centre.z - shell);
          visit(centre.x + dx, centre.y + dy, centre.z + shell);
        } else {
          for (std::int64_t dz = -shell; dz <= shell; ++dz) visit(centre.x + dx, centre.y + dy, centre.z + dz);
        }
      }
    }
    if (candidates.size() < wanted) continue;
    // Every point within `shell` cubes of the query has been seen: done
    // once k of them are that near.
    // (A hair inside the bound: the distances are rounded to float, and an
    // unseen point just beyond it must not tie with the k-th.)
    const double reach = static_cast<double>(shell) * cube_m_;
    const double reach_squared = reach * reach * (1 - 1e-6);
    size_t within = 0;
    for (const auto& candidate : candidates) within += candidate.first <= reach_squared ? 1 : 0;
    if (within >= wanted) break;
  }
  // The k smallest (distance, index) pairs, in no particular order: a fit
  // does not care, and sorting them would cost as much as the search.
  const size_t kept = std::min(wanted, candidates.size());
  if (kept < candidates.size()) {
    std::nth_element(candidates.begin(), candidates.begin() + (kept - 1), candidates.end());
    candidates.resize(kept);
  }
}

}  // namespace hullmap
