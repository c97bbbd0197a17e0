// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/colour_steps.h"

#include <algorithm>
#include <cmath>

#include "atlas/page_sampling.h"

namespace hullmap {
namespace {

// A corner's texture coordinates in texels of its page.
Eigen::Vector2d texelOf(const TexturePage& page, const Eigen::Vector2f& uv) {
  return {static_cast<double>(uv.x()) * page.image.cols, static_cast<double>(uv.y()) * page.image.rows};
}

// One side of a seam: a face's page and the texel positions of the seam's
// two ends and of the face's third corner.
struct SeamSide {
  const TexturePage* page;
  Eigen::Vector2d start, end, opposite;

  // The colour half a texel inside the face from the edge's point at `t`
  // (0 at start, 1 at end).
  std::optional<Eigen::Vector3f> colourInside(double t) const {
    const std::optional<Eigen::Vector2d> texel = halfATexelInside(start + t * (end - start), end - start, opposite);
    if (!texel) return std::nullopt;
    return pageColourAt(page->image, Eigen::Vector2f(static_cast<float>(texel->x() / page->image.cols),
                                                      static_cast<float>(texel->y() / page->image.rows)));
  }
};

}  // namespace

ColourSteps colourSteps(const TexturedMesh& model, const WeldedModel& welded) {
  // A face's side of a seam.
  const auto side = [&](const SeamEdge::Side& edge) {
    const TexturePage& page = model.pages[welded.page[edge.face]];
    return SeamSide{&page, texelOf(page, cornerUv(model, welded, edge.face, edge.start)),
                    texelOf(page, cornerUv(model, welded, edge.face, edge.end)),
                    texelOf(page, cornerUv(model, welded, edge.face, 3 - edge.start - edge.end))};
  };
  ColourSteps steps;
  double seam_sum = 0;
  for (const SeamEdge& seam : seamEdges(model, welded)) {
    const SeamSide one = side(seam.one), other = side(seam.other);
    const double texels = std::max((one.end - one.start).norm(), (other.end - other.start).norm());
    const int samples = std::max(1, static_cast<int>(std::ceil(texels)));
    for (int k = 0; k < samples; ++k) {
      const double t = (k + 0.5) / samples;
      const std::optional<Eigen::Vector3f> a_colour = one.colourInside(t), b_colour = other.colourInside(t);
      if (!a_colour || !b_colour) continue;
      seam_sum += (*a_colour - *b_colour).cwiseAbs().mean();
      ++steps.seam_samples;
    }
  }
  steps.seam_step = steps.seam_samples ? seam_sum / steps.seam_samples : 0;

  double interior_sum = 0;
  for (const TexturePage& page : model.pages) {
    cv::Mat1b inside(page.image.size(), uchar{0});
    for (const auto& corners : page.faces) {
      const Eigen::Vector2d p[3] = {texelOf(page, page.uvs[corners[0]]), texelOf(page, page.uvs[corners[1]]),
                                    texelOf(page, page.uvs[corners[2]])};
      const double twice_area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
      if (!(std::abs(twice_area) > 1e-12)) continue;
      const Eigen::Vector2d low = p[0].cwiseMin(p[1]).cwiseMin(p[2]), high = p[0].cwiseMax(p[1]).cwiseMax(p[2]);
      for (int y = std::max(0, static_cast<int>(low.y())); y <= std::min(page.image.rows - 1, static_cast<int>(high.y())); ++y) {
        for (int x = std::max(0, static_cast<int>(low.x())); x <= std::min(page.image.cols - 1, static_cast<int>(high.x())); ++x) {
          const Eigen::Vector2d q(x + 0.5, y + 0.5);  // the texel's centre
          bool in = true;
          for (int i = 0; i < 3 && in; ++i) {
            const Eigen::Vector2d& b = p[(i + 1) % 3];
            const Eigen::Vector2d& c = p[(i + 2) % 3];
            in = ((b - q).x() * (c - q).y() - (b - q).y() * (c - q).x()) / twice_area >= 0;
          }
          if (in) inside(y, x) = 255;
        }
      }
    }
    const auto step = [&](int y0, int x0, int y1, int x1) {
      if (!inside(y0, x0) || !inside(y1, x1)) return;
      double sum = 0;
      for (int c = 0; c < 3; ++c) sum += std::abs(static_cast<double>(page.image(y0, x0)[c]) - page.image(y1, x1)[c]);
      interior_sum += sum / 3;
      ++steps.interior_pairs;
    };
    for (int y = 0; y < page.image.rows; ++y) {
      for (int x = 0; x < page.image.cols; ++x) {
        if (x + 1 < page.image.cols) step(y, x, y, x + 1);
        if (y + 1 < page.image.rows) step(y, x, y + 1, x);
      }
    }
  }
  steps.interior_step = steps.interior_pairs ? interior_sum / steps.interior_pairs : 0;
  return steps;
}

}  // namespace hullmap
