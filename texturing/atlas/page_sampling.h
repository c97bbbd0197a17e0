// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "atlas/texture_atlas.h"

namespace hullmap {

// A page's colour (BGR) at texture coordinates `uv` (glTF's: (0, 0) the
// page's top-left corner, (1, 1) its bottom-right), bilinear, as a
// viewer's linear filter shows it close up; nullopt where its 2 x 2
// texels leave the page (within half a texel of its border, which the
// atlas's padding keeps clear of every face).
std::optional<Eigen::Vector3f> pageColourAt(const cv::Mat3b& page, const Eigen::Vector2f& uv);

// The texture coordinates of the point of a page's face with barycentric
// coordinates `bary`.
Eigen::Vector2f uvAt(const TexturePage& page, std::uint32_t face, const Eigen::Vector3f& bary);

}  // namespace hullmap
