// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include "atlas/chart_raster.h"
#include "atlas/texture_atlas.h"

namespace hullmap {

// The charts of a page: its faces (indices into page.faces) grouped
// through the vertices they share (the atlas numbers a vertex once per
// chart), in the order of their first faces.
std::vector<std::vector<std::uint32_t>> chartsOfPage(const TexturePage& page);

// A texture coordinate in texels of its page, texel centres at integers.
Eigen::Vector2d texelCentred(const TexturePage& page, const Eigen::Vector2f& uv);

// Which of a chart's faces each texel of its rectangle on the page shows
// (chart_raster.h), `padding` texels round it included; the rectangle is
// clipped to the page.
struct ChartRaster {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<TexelFace> texels;  // row after row; TexelFace::triangle indexes the chart's faces
};
ChartRaster rasterOfChart(const TexturePage& page, const std::vector<std::uint32_t>& chart, int padding);

}  // namespace hullmap
