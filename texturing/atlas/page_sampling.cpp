// SPDX-License-Identifier: GPL-3.0-or-later
#include "atlas/page_sampling.h"

#include "restoration/channel_sampling.h"

namespace hullmap {

std::optional<Eigen::Vector3f> pageColourAt(const cv::Mat3b& page, const Eigen::Vector2f& uv) {
  // Texel centres lie at (i + 0.5) / size.
  const double x = static_cast<double>(uv.x()) * page.cols - 0.5, y = static_cast<double>(uv.y()) * page.rows - 0.5;
  Eigen::Vector3f colour;
  for (int c = 0; c < 3; ++c) {
    const std::optional<float> value = bilinearSample(page, x, y, c);
    if (!value) return std::nullopt;
    colour[c] = *value;
  }
  return colour;
}

Eigen::Vector2f uvAt(const TexturePage& page, std::uint32_t face, const Eigen::Vector3f& bary) {
  const auto& corners = page.faces[face];
  return bary[0] * page.uvs[corners[0]] + bary[1] * page.uvs[corners[1]] + bary[2] * page.uvs[corners[2]];
}

}  // namespace hullmap
