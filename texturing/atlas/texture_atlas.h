// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "dataset/triangle_mesh.h"
#include "radiometry/lighting_model.h"
#include "geometry/frame_views.h"

namespace hullmap {

// A page of the texture atlas and the faces it colours.
struct TexturePage {
  cv::Mat3b image;                                  // BGR
  std::vector<Eigen::Vector3f> positions;           // world frame, metres
  std::vector<Eigen::Vector2f> uvs;                 // glTF's: (0, 0) the image's top-left corner, (1, 1) its bottom-right
  std::vector<std::array<std::uint32_t, 3>> faces;  // into positions and uvs
};

struct TexturedMesh {
  std::vector<TexturePage> pages;
  TriangleMesh untextured;  // the faces no view sees, with the mesh's vertex colours
  int padding_px = 2;       // texels sampled round each chart (TextureAtlasOptions::padding_px)
  size_t charts = 0;
  long texels = 0;          // texels sampled, padding included
};

struct TextureAtlasOptions {
  int max_page_px = 4096;  // a page's width and height at most
  int padding_px = 2;      // texels sampled round each chart, against bleeding when a viewer blends mipmaps
  // Where given, each texel's linear intensity is divided by its gain in
  // its view (radiometry/lighting_model.h): the colour the point would
  // show on the axis at the reference distance, squarely lit, whatever
  // the distance and the pixel it was seen from.
  std::optional<LightingModel> compensate;
};

// The texture atlas of a mesh whose faces each have a view (`label`, an
// index into `views`, or kNoView). Faces of one view that share edges make
// a chart; a chart's texels are its view's pixels, one for one (the texture
// is as sharp as the images), turned where that makes its rectangle a
// quarter smaller or more. Each texel is the colour of the point of the
// chart's face under it (its corners placed at their green projections,
// the point found by its barycentric coordinates there), each channel
// sampled bilinearly where that channel's own exact projection of the
// point lands: the texture carries no chromatic aberration. Charts are
// packed by the skyline rule (chart_packing.h) onto pages of at most
// max_page_px a side, as many pages as they need. `image_of(view)` gives a view's BGR image; it is
// called once per view that colours a chart, from several threads at once.
// InputError where a chart is larger than a page.
TexturedMesh buildTextureAtlas(const TriangleMesh& mesh, const std::vector<FrameView>& views,
                               const std::vector<int>& label, const std::function<cv::Mat3b(size_t)>& image_of,
                               const TextureAtlasOptions& options = {});

}  // namespace hullmap
