// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>

#include "atlas/texture_atlas.h"

namespace hullmap::testing_support {

// A chart as the atlas lays one out, by hand: the squares of columns
// i0..i1 and rows j0..j1 of a flat lattice of 5 cm squares (two faces
// each, x offset by `x_offset` metres), on `page` with lattice point
// (i0, j0) at texel corner `origin` and `texels` texels a square, its own
// copy of each vertex. Its texels and `margin` texels round them are
// painted `colour`. Charts that share lattice points share their
// positions to the bit, as the atlas' copies of a vertex do.
inline void appendChart(TexturePage& page, int i0, int i1, int j0, int j1, const Eigen::Vector2i& origin, int texels,
                        const cv::Vec3b& colour, float x_offset = 0, int margin = 3) {
  const auto first = static_cast<std::uint32_t>(page.positions.size());
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      page.positions.emplace_back(x_offset + 0.05f * static_cast<float>(i), 0.05f * static_cast<float>(j), 1.0f);
      page.uvs.emplace_back(static_cast<float>(origin.x() + (i - i0) * texels) / static_cast<float>(page.image.cols),
                            static_cast<float>(origin.y() + (j - j0) * texels) / static_cast<float>(page.image.rows));
    }
  }
  const int columns = i1 - i0 + 1;
  const auto at = [&](int i, int j) { return first + static_cast<std::uint32_t>((j - j0) * columns + (i - i0)); };
  for (int j = j0; j < j1; ++j) {
    for (int i = i0; i < i1; ++i) {
      page.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      page.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  page.image(cv::Rect(origin.x() - margin, origin.y() - margin, (i1 - i0) * texels + 2 * margin,
                      (j1 - j0) * texels + 2 * margin))
      .setTo(colour);
}

// A plate of 8 x 8 squares split down its middle into two charts, the
// left painted `left` and the right `right`, and a chart elsewhere (10 m
// away) painted `alone` that touches neither, on one 128 x 128 page with
// `texels` (8) texels a square: the left half's texels x 4 to 36, the
// right's 44 to 76, the lone chart's 88 to 120; each painted 3 texels
// beyond.
inline TexturedMesh splitPlateAndALoneChart(const cv::Vec3b& left, const cv::Vec3b& right, const cv::Vec3b& alone,
                                           int texels = 8) {
  TexturedMesh model;
  TexturePage& page = model.pages.emplace_back();
  page.image = cv::Mat3b(128, 128, cv::Vec3b(0, 0, 0));
  appendChart(page, 0, 4, 0, 8, {4, 4}, texels, left);
  appendChart(page, 4, 8, 0, 8, {44, 4}, texels, right);
  appendChart(page, 0, 4, 0, 4, {88, 4}, texels, alone, 10.0f);
  return model;
}

}  // namespace hullmap::testing_support
