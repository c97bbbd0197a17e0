// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace hullmap {

// The face a texel shows: its index among the triangles and its
// barycentric coordinates at the texel's centre.
struct TexelFace {
  std::uint32_t triangle = 0;
  Eigen::Vector3d bary = Eigen::Vector3d::Zero();
  bool found = false;  // false: the texel lies beyond every triangle's padding
};

// For each texel of the rectangle x0 <= x < x0 + width, y0 <= y < y0 +
// height (texel centres at the integer points of the triangles' plane),
// row after row: the triangle it lies deepest inside, or, in the padding
// round a chart, the one it lies least outside, up to `padding` texels
// away. A chart's padding so repeats its edge's colours outwards, and a
// viewer's mipmaps blend no black from beside it.
std::vector<TexelFace> texelFaces(const std::vector<std::array<Eigen::Vector2d, 3>>& triangles, int x0, int y0,
                                  int width, int height, int padding);

}  // namespace hullmap
