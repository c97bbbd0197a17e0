// SPDX-License-Identifier: GPL-3.0-or-later
#include "levelling/page_charts.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace hullmap {

std::vector<std::vector<std::uint32_t>> chartsOfPage(const TexturePage& page) {
  std::vector<std::uint32_t> parent(page.positions.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const auto& [a, b, c] : page.faces) {
    for (const std::uint32_t other : {b, c}) {
      const std::uint32_t ra = root(a), ro = root(other);
      if (ra != ro) parent[std::max(ra, ro)] = std::min(ra, ro);
    }
  }
  std::vector<std::vector<std::uint32_t>> charts;
  std::vector<int> chart_of_root(page.positions.size(), -1);
  for (std::uint32_t f = 0; f < page.faces.size(); ++f) {
    int& chart = chart_of_root[root(page.faces[f][0])];
    if (chart < 0) {
      chart = static_cast<int>(charts.size());
      charts.emplace_back();
    }
    charts[chart].push_back(f);
  }
  return charts;
}

Eigen::Vector2d texelCentred(const TexturePage& page, const Eigen::Vector2f& uv) {
  return {static_cast<double>(uv.x()) * page.image.cols - 0.5, static_cast<double>(uv.y()) * page.image.rows - 0.5};
}

ChartRaster rasterOfChart(const TexturePage& page, const std::vector<std::uint32_t>& chart, int padding) {
  std::vector<std::array<Eigen::Vector2d, 3>> triangles;
  Eigen::Vector2d low = Eigen::Vector2d::Constant(INFINITY), high = -low;
  for (const std::uint32_t f : chart) {
    std::array<Eigen::Vector2d, 3>& triangle = triangles.emplace_back();
    for (int i = 0; i < 3; ++i) {
      triangle[i] = texelCentred(page, page.uvs[page.faces[f][i]]);
      low = low.cwiseMin(triangle[i]);
      high = high.cwiseMax(triangle[i]);
    }
  }
  ChartRaster raster;
  raster.x0 = std::max(0, static_cast<int>(std::floor(low.x())) - padding);
  raster.y0 = std::max(0, static_cast<int>(std::floor(low.y())) - padding);
  const int x1 = std::min(page.image.cols - 1, static_cast<int>(std::ceil(high.x())) + padding);
  const int y1 = std::min(page.image.rows - 1, static_cast<int>(std::ceil(high.y())) + padding);
  raster.width = x1 - raster.x0 + 1;
  raster.height = y1 - raster.y0 + 1;
  raster.texels = texelFaces(triangles, raster.x0, raster.y0, raster.width, raster.height, padding);
  return raster;
}

}  // namespace hullmap
