// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/neighbour_grid.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace hullmap {
namespace {

// The k nearest of a single query lie within about this many shells of
// cubes round the query's: more shells visit more (mostly empty) cubes,
// fewer gather more points beyond the k-th.
constexpr double kShellsPerQuery = 2.5;
// For every point's: the cubes' side in radii of its k nearest. The 27
// cubes round a point reach at least a cube's side from it: wider cubes
// make a second search rarer, narrower ones compare with fewer points (on
// a fused cloud: 3.1 us a point at 1 radius, 2.6 at 1.2, 2.5 at 1.5).
constexpr double kRadiiPerCube = 1.5;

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

NeighbourGrid::NeighbourGrid(const std::vector<Eigen::Vector3f>& points, int k, Queries queries) : points_(points) {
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
  cube_m_ = std::max(queries == Queries::kSingle ? radius / kShellsPerQuery : radius * kRadiiPerCube, 1e-6);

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
      candidates.emplace_back(squaredDistance(points_[index], query), index);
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
        candidates.emplace_back(squaredDistance(points_[index], query), index);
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

void NeighbourGrid::forEachPointsNearest(int k, const Visit& visit) const {
  if (points_.size() < 2 || k <= 0) return;
  const size_t others = std::min(static_cast<size_t>(k), points_.size() - 1);
  std::vector<const std::pair<const VoxelKey, std::pair<std::uint32_t, std::uint32_t>>*> cubes;
  cubes.reserve(cubes_.size());
  for (const auto& cube : cubes_) cubes.push_back(&cube);
#pragma omp parallel
  {
    // The points of the 27 cubes round the cube at hand, coordinates apart
    // so that their distances are computed in vectors.
    std::vector<float> xs, ys, zs, squared;
    std::vector<std::uint32_t> indices;
    std::vector<Neighbour> found;
#pragma omp for schedule(dynamic, 64)
    for (long c = 0; c < static_cast<long>(cubes.size()); ++c) {
      const VoxelKey& key = cubes[c]->first;
      xs.clear();
      ys.clear();
      zs.clear();
      indices.clear();
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        for (std::int64_t dy = -1; dy <= 1; ++dy) {
          for (std::int64_t dz = -1; dz <= 1; ++dz) {
            const auto near = cubes_.find({key.x + dx, key.y + dy, key.z + dz});
            if (near == cubes_.end()) continue;
            for (std::uint32_t slot = near->second.first; slot < near->second.second; ++slot) {
              const std::uint32_t index = order_[slot];
              xs.push_back(points_[index].x());
              ys.push_back(points_[index].y());
              zs.push_back(points_[index].z());
              indices.push_back(index);
            }
          }
        }
      }
      squared.resize(indices.size());
      // The 27 cubes' block, whose faces bound how far it certainly holds every point.
      const Eigen::Vector3d low = Eigen::Vector3d(key.x - 1, key.y - 1, key.z - 1) * cube_m_;
      const Eigen::Vector3d high = low + Eigen::Vector3d::Constant(3 * cube_m_);
      const auto [begin, end] = cubes[c]->second;
      for (std::uint32_t slot = begin; slot < end; ++slot) {
        const std::uint32_t point = order_[slot];
        const Eigen::Vector3f& query = points_[point];
        const float qx = query.x(), qy = query.y(), qz = query.z();
        const size_t candidates = indices.size();
#pragma omp simd
        for (size_t j = 0; j < candidates; ++j) {
          // squaredDistance, in vectors.
          const float ex = xs[j] - qx, ey = ys[j] - qy, ez = zs[j] - qz;
          squared[j] = ex * ex + ey * ey + ez * ez;
        }
        found.clear();
        for (size_t j = 0; j < candidates; ++j) {
          if (indices[j] != point) found.emplace_back(squared[j], indices[j]);
        }
        bool certain = false;
        if (found.size() >= others) {
          std::nth_element(found.begin(), found.begin() + (others - 1), found.end());
          const Eigen::Vector3d q = query.cast<double>();
          const double reach = std::min((q - low).minCoeff(), (high - q).minCoeff());
          // A hair inside the bound, as in nearest().
          certain = found[others - 1].first <= reach * reach * (1 - 1e-6);
        }
        if (certain) {
          found.resize(others);
        } else {
          // Too few points round it for the block to be sure (a stray, or
          // the sheet's edge): a single query, which searches as far as it must.
          nearest(query, static_cast<int>(others + 1), found);
          found.erase(std::remove_if(found.begin(), found.end(), [&](const Neighbour& n) { return n.second == point; }),
                      found.end());
        }
        std::sort(found.begin(), found.end());
        found.resize(std::min(found.size(), others));
        visit(point, found);
      }
    }
  }
}

}  // namespace hullmap
