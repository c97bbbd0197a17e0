// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/neighbour_grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace hullmap {
namespace {

// The k nearest by comparing with every point (ties by index), in index order.
std::vector<std::uint32_t> bruteForceNearest(const std::vector<Eigen::Vector3f>& points, const Eigen::Vector3f& query,
                                             int k) {
  std::vector<std::pair<float, std::uint32_t>> all;
  for (std::uint32_t i = 0; i < points.size(); ++i) all.emplace_back((points[i] - query).squaredNorm(), i);
  std::sort(all.begin(), all.end());
  std::vector<std::uint32_t> nearest;
  for (size_t i = 0; i < all.size() && static_cast<int>(i) < k; ++i) nearest.push_back(all[i].second);
  std::sort(nearest.begin(), nearest.end());
  return nearest;
}

// A wavy sheet with a denser patch, a duplicated point and a few strays off
// it: a grid sized for the sheet must still find what lies beyond its shells.
std::vector<Eigen::Vector3f> scannedSheet() {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> across(-0.2f, 0.2f), patch(0.0f, 0.03f);
  std::normal_distribution<float> noise(0, 0.001f);
  std::vector<Eigen::Vector3f> points;
  const auto sheet = [](float x, float y) { return 0.02f * std::sin(20 * x) + 0.3f * y * y; };
  for (int i = 0; i < 6000; ++i) {
    const float x = across(random), y = across(random);
    points.emplace_back(x, y, sheet(x, y) + noise(random));
  }
  for (int i = 0; i < 2000; ++i) {
    const float x = patch(random), y = patch(random);
    points.emplace_back(x, y, sheet(x, y) + noise(random));
  }
  points.push_back(points[10]);
  for (int i = 0; i < 5; ++i) points.emplace_back(across(random), across(random), 0.5f + across(random));
  return points;
}

// The indices the grid found, ascending.
std::vector<std::uint32_t> indicesOf(const std::vector<NeighbourGrid::Neighbour>& found) {
  std::vector<std::uint32_t> indices;
  for (const auto& [squared_distance, index] : found) indices.push_back(index);
  std::sort(indices.begin(), indices.end());
  return indices;
}

TEST(NeighbourGrid, FindsExactlyTheNearestAsComparingWithEveryPointDoes) {
  const std::vector<Eigen::Vector3f> points = scannedSheet();
  std::mt19937 random(3);
  std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(points.size() - 1));
  std::vector<NeighbourGrid::Neighbour> found;
  for (int k : {1, 6, 64, 512}) {
    const NeighbourGrid grid(points, k);
    for (int q = 0; q < 100; ++q) {
      const Eigen::Vector3f query = points[pick(random)];
      grid.nearest(query, k, found);
      ASSERT_EQ(indicesOf(found), bruteForceNearest(points, query, k)) << "k " << k << ", query " << q;
    }
    // A query away from every point, and one among the strays.
    for (const Eigen::Vector3f& query : {Eigen::Vector3f(1, 1, 1), points.back()}) {
      grid.nearest(query, k, found);
      ASSERT_EQ(indicesOf(found), bruteForceNearest(points, query, k)) << "k " << k;
    }
  }
}

// Every point's nearest others, nearest first (ties by index), by comparing
// with every point.
std::vector<NeighbourGrid::Neighbour> bruteForceNearestOthers(const std::vector<Eigen::Vector3f>& points,
                                                              std::uint32_t point, int k) {
  std::vector<NeighbourGrid::Neighbour> all;
  for (std::uint32_t i = 0; i < points.size(); ++i) {
    if (i != point) all.emplace_back(NeighbourGrid::squaredDistance(points[i], points[point]), i);
  }
  const size_t kept = std::min(all.size(), static_cast<size_t>(k));
  std::partial_sort(all.begin(), all.begin() + kept, all.end());
  all.resize(kept);
  return all;
}

TEST(NeighbourGrid, FindsEveryPointsNearestOthersAsComparingWithEveryPointDoes) {
  const std::vector<Eigen::Vector3f> points = scannedSheet();
  for (int k : {1, 25, 300}) {
    const NeighbourGrid grid(points, k, NeighbourGrid::Queries::kEveryPoint);
    std::vector<std::vector<NeighbourGrid::Neighbour>> found(points.size());
    std::vector<int> visits(points.size(), 0);
    grid.forEachPointsNearest(k, [&](std::uint32_t point, const std::vector<NeighbourGrid::Neighbour>& nearest) {
      found[point] = nearest;
      ++visits[point];  // each point is visited once, so no two threads write one element
    });
    for (std::uint32_t point = 0; point < points.size(); ++point) {
      ASSERT_EQ(visits[point], 1) << "k " << k << ", point " << point;
      ASSERT_EQ(found[point], bruteForceNearestOthers(points, point, k)) << "k " << k << ", point " << point;
    }
  }
}

TEST(NeighbourGrid, ReturnsEveryPointWhenAskedForMoreThanItHolds) {
  const std::vector<Eigen::Vector3f> points = {{0, 0, 0}, {0.001f, 0, 0}, {0, 0.002f, 0}, {0, 0, 0}};
  const NeighbourGrid grid(points, 10);
  std::vector<NeighbourGrid::Neighbour> found;
  grid.nearest({0, 0, 0}, 10, found);
  EXPECT_EQ(indicesOf(found), (std::vector<std::uint32_t>{0, 1, 2, 3}));
  grid.nearest({0, 0, 0}, 2, found);  // the point and its duplicate
  EXPECT_EQ(indicesOf(found), (std::vector<std::uint32_t>{0, 3}));
  int visited = 0;
  grid.forEachPointsNearest(10, [&](std::uint32_t, const std::vector<NeighbourGrid::Neighbour>& nearest) {
    EXPECT_EQ(nearest.size(), 3u);  // the other three
#pragma omp atomic
    ++visited;
  });
  EXPECT_EQ(visited, 4);
  const std::vector<Eigen::Vector3f> none;
  const NeighbourGrid empty(none, 4);
  empty.nearest({0, 0, 0}, 4, found);
  EXPECT_TRUE(found.empty());
  empty.forEachPointsNearest(4, [&](std::uint32_t, const std::vector<NeighbourGrid::Neighbour>&) { ADD_FAILURE(); });
}

}  // namespace
}  // namespace hullmap
