// SPDX-License-Identifier: GPL-3.0-or-later
#include "atlas/chart_raster.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hullmap {

std::vector<TexelFace> texelFaces(const std::vector<std::array<Eigen::Vector2d, 3>>& triangles, int x0, int y0,
                                  int width, int height, int padding) {
  // Per texel: how far inside its best triangle it lies (texels; negative: outside).
  std::vector<double> depth(static_cast<size_t>(width) * height, -std::numeric_limits<double>::infinity());
  std::vector<TexelFace> texels(depth.size());
  for (std::uint32_t k = 0; k < triangles.size(); ++k) {
    const std::array<Eigen::Vector2d, 3>& p = triangles[k];
    const double twice_area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (!(std::abs(twice_area) > 1e-12)) continue;
    const Eigen::Vector2d low = p[0].cwiseMin(p[1]).cwiseMin(p[2]), high = p[0].cwiseMax(p[1]).cwiseMax(p[2]);
    const int u0 = std::max(static_cast<int>(std::floor(low.x())) - padding, x0);
    const int v0 = std::max(static_cast<int>(std::floor(low.y())) - padding, y0);
    const int u1 = std::min(static_cast<int>(std::ceil(high.x())) + padding, x0 + width - 1);
    const int v1 = std::min(static_cast<int>(std::ceil(high.y())) + padding, y0 + height - 1);
    // Each corner's opposite edge length, to turn barycentric coordinates
    // into distances from the edges.
    double edge[3];
    for (int i = 0; i < 3; ++i) edge[i] = (p[(i + 2) % 3] - p[(i + 1) % 3]).norm();
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const Eigen::Vector2d q(u, v);
        Eigen::Vector3d bary;
        for (int i = 0; i < 3; ++i) {
          const Eigen::Vector2d& b = p[(i + 1) % 3];
          const Eigen::Vector2d& c = p[(i + 2) % 3];
          bary[i] = ((b - q).x() * (c - q).y() - (b - q).y() * (c - q).x()) / twice_area;
        }
        double inside = std::numeric_limits<double>::infinity();
        for (int i = 0; i < 3; ++i) inside = std::min(inside, bary[i] * std::abs(twice_area) / edge[i]);
        if (inside < -padding) continue;
        const size_t t = static_cast<size_t>(v - y0) * width + (u - x0);
        if (inside > depth[t]) {
          depth[t] = inside;
          texels[t] = {k, bary, true};
        }
      }
    }
  }
  return texels;
}

}  // namespace hullmap
