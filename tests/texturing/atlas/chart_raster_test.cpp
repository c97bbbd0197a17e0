// SPDX-License-Identifier: GPL-3.0-or-later
#include "atlas/chart_raster.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace hullmap {
namespace {

// The texel of the rectangle at (u, v).
const TexelFace& at(const std::vector<TexelFace>& texels, int x0, int y0, int width, int u, int v) {
  return texels[static_cast<size_t>(v - y0) * width + (u - x0)];
}

// The distance from a point to a triangle (0 inside).
double distanceToTriangle(const std::array<Eigen::Vector2d, 3>& p, const Eigen::Vector2d& q) {
  double nearest = INFINITY;
  int sides = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d &a = p[i], &b = p[(i + 1) % 3];
    const double t = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    nearest = std::min(nearest, (a + t * (b - a) - q).norm());
    const Eigen::Vector2d e = b - a, f = q - a;
    sides += e.x() * f.y() - e.y() * f.x() >= 0;
  }
  return sides == 3 || sides == 0 ? 0 : nearest;
}

TEST(ChartRaster, GivesEachTexelInsideATriangleItsBarycentricCoordinates) {
  const std::vector<std::array<Eigen::Vector2d, 3>> triangles = {
      {Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0), Eigen::Vector2d(0, 10)}};
  const int x0 = -5, y0 = -5, width = 20, height = 20, padding = 2;
  const std::vector<TexelFace> texels = texelFaces(triangles, x0, y0, width, height, padding);
  ASSERT_EQ(texels.size(), static_cast<size_t>(width * height));
  long inside = 0;
  for (int v = y0; v < y0 + height; ++v) {
    for (int u = x0; u < x0 + width; ++u) {
      const TexelFace& texel = at(texels, x0, y0, width, u, v);
      // How far the texel centre lies beyond the nearest edge's line
      // (padding measures this) and from the triangle itself (more, off a corner).
      const double beyond_edges = std::max({-static_cast<double>(u), -static_cast<double>(v), (u + v - 10) / std::sqrt(2.0), 0.0});
      const double distance = distanceToTriangle(triangles[0], Eigen::Vector2d(u, v));
      if (beyond_edges > padding + 1e-9) {
        EXPECT_FALSE(texel.found) << u << ", " << v;
        continue;
      }
      if (distance > padding + 1e-9) continue;  // off a corner: either way
      ASSERT_TRUE(texel.found) << u << ", " << v;
      EXPECT_EQ(texel.triangle, 0u);
      EXPECT_NEAR(texel.bary.sum(), 1, 1e-12);
      // The coordinates give the texel's centre back.
      const Eigen::Vector2d point = texel.bary[0] * triangles[0][0] + texel.bary[1] * triangles[0][1] + texel.bary[2] * triangles[0][2];
      EXPECT_NEAR(point.x(), u, 1e-9);
      EXPECT_NEAR(point.y(), v, 1e-9);
      inside += texel.bary.minCoeff() >= 0;
    }
  }
  EXPECT_EQ(inside, 66) << "the lattice points of the closed triangle: 11 + 10 + ... + 1";
  // Padding one and two texels off the long edge; none three off.
  EXPECT_TRUE(at(texels, x0, y0, width, -1, 4).found);
  EXPECT_TRUE(at(texels, x0, y0, width, -2, 4).found);
  EXPECT_FALSE(at(texels, x0, y0, width, -3, 4).found);
}

TEST(ChartRaster, GivesATexelToTheTriangleItLiesDeepestInside) {
  // A square split along its diagonal from (0, 0) to (8, 8); a second
  // chart's triangle further off.
  const std::vector<std::array<Eigen::Vector2d, 3>> triangles = {
      {Eigen::Vector2d(0, 0), Eigen::Vector2d(8, 0), Eigen::Vector2d(8, 8)},
      {Eigen::Vector2d(0, 0), Eigen::Vector2d(8, 8), Eigen::Vector2d(0, 8)}};
  const int x0 = -3, y0 = -3, width = 15, height = 15;
  const std::vector<TexelFace> texels = texelFaces(triangles, x0, y0, width, height, 2);
  EXPECT_EQ(at(texels, x0, y0, width, 6, 2).triangle, 0u);  // below the diagonal
  EXPECT_EQ(at(texels, x0, y0, width, 2, 6).triangle, 1u);  // above it
  // In the padding beyond the square's right edge: the lower triangle,
  // which that edge belongs to.
  EXPECT_EQ(at(texels, x0, y0, width, 9, 4).triangle, 0u);
  EXPECT_TRUE(at(texels, x0, y0, width, 9, 4).found);
  EXPECT_EQ(at(texels, x0, y0, width, 4, 9).triangle, 1u);
  // Three texels beyond the right edge: no triangle's padding reaches it.
  EXPECT_FALSE(at(texels, x0, y0, width, 11, 4).found);
}

}  // namespace
}  // namespace hullmap
