// SPDX-License-Identifier: GPL-3.0-or-later
#include "levelling/local_seam_levelling.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <deque>
#include <unordered_map>

#include "atlas/page_sampling.h"
#include "atlas/welded_model.h"
#include "levelling/page_charts.h"
#include "restoration/channel_sampling.h"

namespace hullmap {
namespace {

// Which texels of its rectangle a chart's faces cover (padding not included).
struct ChartMask {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<std::uint8_t> inside;  // row after row
};

ChartMask maskOfChart(const TexturePage& page, const std::vector<std::uint32_t>& chart) {
  const ChartRaster raster = rasterOfChart(page, chart, 0);
  ChartMask mask{raster.x0, raster.y0, raster.width, raster.height, std::vector<std::uint8_t>(raster.texels.size())};
  for (size_t i = 0; i < raster.texels.size(); ++i) mask.inside[i] = raster.texels[i].found;
  return mask;
}

// The colour each seam texel of a chart is to take (by its index in the
// chart's rectangle): summed, with counts. Seam texels are few; a map
// keeps a dive's atlas from needing a second copy of every texel.
struct SeamTarget {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
};
using SeamTargets = std::unordered_map<size_t, SeamTarget>;

// The padding round a chart changes as the chart's edge beside it did:
// each padding texel by the change of the inside texel nearest its point
// of its face (its barycentric coordinates clamped to the face, then half
// a texel towards the face's centroid).
template <typename Inside>
void followInPadding(TexturePage& page, const std::vector<std::uint32_t>& chart, const ChartRaster& padded,
                     const cv::Mat3b& before, const Inside& inside_at_page) {
  for (int y = 0; y < padded.height; ++y) {
    for (int x = 0; x < padded.width; ++x) {
      const TexelFace& texel = padded.texels[static_cast<size_t>(y) * padded.width + x];
      const int px = padded.x0 + x, py = padded.y0 + y;
      if (!texel.found || inside_at_page(px, py)) continue;
      Eigen::Vector3d bary = texel.bary.cwiseMax(0.0);
      bary /= bary.sum();
      Eigen::Vector2d point = Eigen::Vector2d::Zero(), centroid = Eigen::Vector2d::Zero();
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2d corner = texelCentred(page, page.uvs[page.faces[chart[texel.triangle]][i]]);
        point += bary[i] * corner;
        centroid += corner / 3;
      }
      // From the face's edge half a texel in, to round onto a texel inside.
      if ((centroid - point).norm() > 0.5) point += 0.5 * (centroid - point).normalized();
      const int nx = static_cast<int>(std::lround(point.x())), ny = static_cast<int>(std::lround(point.y()));
      if (!inside_at_page(nx, ny)) continue;
      const cv::Vec3b& now = page.image(ny, nx);
      const cv::Vec3b& was = before(ny - padded.y0, nx - padded.x0);
      cv::Vec3b& colour = page.image(py, px);
      for (int c = 0; c < 3; ++c) colour[c] = toByte(static_cast<float>(colour[c] + now[c] - was[c]));
    }
  }
}

// A chart's texels inside its faces, their new colours solved for.
void levelChart(TexturePage& page, const std::vector<std::uint32_t>& chart, const SeamTargets& targets,
                const ChartMask& mask, int padding_px, const LocalSeamLevellingOptions& options,
                LocalSeamLevellingSummary& summary) {
  const ChartRaster padded = rasterOfChart(page, chart, padding_px);
  const cv::Mat3b before = page.image(cv::Rect(padded.x0, padded.y0, padded.width, padded.height)).clone();
  const int width = mask.width, height = mask.height, x0 = mask.x0, y0 = mask.y0;
  const auto at = [&](int x, int y) { return static_cast<size_t>(y) * width + x; };
  const auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < width && y < height && mask.inside[at(x, y)]; };
  const auto on_seam = [&](int x, int y) { return targets.count(at(x, y)) > 0; };
  // Each inside texel's distance in texel steps from the nearest seam texel (breadth first, within the chart).
  std::vector<int> distance(mask.inside.size(), -1);
  std::deque<std::pair<int, int>> queue;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (inside(x, y) && on_seam(x, y)) {
        distance[at(x, y)] = 0;
        queue.emplace_back(x, y);
      }
    }
  }
  if (queue.empty()) return;
  constexpr int kSteps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  while (!queue.empty()) {
    const auto [x, y] = queue.front();
    queue.pop_front();
    if (distance[at(x, y)] >= options.strip_px) continue;
    for (const auto& step : kSteps) {
      const int nx = x + step[0], ny = y + step[1];
      if (inside(nx, ny) && distance[at(nx, ny)] < 0) {
        distance[at(nx, ny)] = distance[at(x, y)] + 1;
        queue.emplace_back(nx, ny);
      }
    }
  }
  // Unknowns: the strip's texels off the seam.
  std::vector<int> unknown(mask.inside.size(), -1);
  std::vector<std::pair<int, int>> strip;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int d = distance[at(x, y)];
      if (d > 0 && d < options.strip_px) {
        unknown[at(x, y)] = static_cast<int>(strip.size());
        strip.emplace_back(x, y);
      }
    }
  }
  const auto original = [&](int x, int y) {
    const cv::Vec3b& colour = page.image(y0 + y, x0 + x);
    return Eigen::Vector3d(colour[0], colour[1], colour[2]);
  };
  const auto fixed = [&](int x, int y) {  // a seam texel's target, else the texel as it is
    const auto target = targets.find(at(x, y));
    return target != targets.end() ? Eigen::Vector3d(target->second.sum / target->second.count) : original(x, y);
  };
  // Per strip texel: sum over its inside neighbours q of (f_p - f_q) = sum of (g_p - g_q).
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(static_cast<Eigen::Index>(strip.size()), 3);
  for (size_t k = 0; k < strip.size(); ++k) {
    const auto [x, y] = strip[k];
    int neighbours = 0;
    for (const auto& step : kSteps) {
      const int nx = x + step[0], ny = y + step[1];
      if (!inside(nx, ny)) continue;  // the chart's other edges: free
      ++neighbours;
      rhs.row(static_cast<Eigen::Index>(k)) += (original(x, y) - original(nx, ny)).transpose();
      const int other = unknown[at(nx, ny)];
      if (other >= 0) {
        entries.emplace_back(k, other, -1.0);
      } else {
        rhs.row(static_cast<Eigen::Index>(k)) += fixed(nx, ny).transpose();
      }
    }
    entries.emplace_back(k, k, neighbours);
  }
  // Seam texels take their targets.
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (!inside(x, y) || !on_seam(x, y)) continue;
      const Eigen::Vector3d target = fixed(x, y);
      cv::Vec3b& colour = page.image(y0 + y, x0 + x);
      for (int c = 0; c < 3; ++c) colour[c] = toByte(static_cast<float>(target[c]));
      ++summary.seam_texels;
    }
  }
  if (!strip.empty()) {
    Eigen::SparseMatrix<double> laplacian(static_cast<Eigen::Index>(strip.size()), static_cast<Eigen::Index>(strip.size()));
    laplacian.setFromTriplets(entries.begin(), entries.end());
    // Every strip texel reaches a fixed one (a seam's or the strip's far
    // side), so the matrix is positive definite.
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(laplacian);
    const Eigen::MatrixX3d solution = solver.solve(rhs);
    double change = 0;
    for (size_t k = 0; k < strip.size(); ++k) {
      const auto [x, y] = strip[k];
      cv::Vec3b& colour = page.image(y0 + y, x0 + x);
      for (int c = 0; c < 3; ++c) {
        const uchar value = toByte(static_cast<float>(solution(static_cast<Eigen::Index>(k), c)));
        change += std::abs(static_cast<double>(value) - colour[c]);
        colour[c] = value;
      }
    }
    summary.strip_texels += static_cast<long>(strip.size());
    summary.mean_change += change;  // summed here; the mean is taken at the end
  }
  followInPadding(page, chart, padded, before, [&](int px, int py) { return inside(px - x0, py - y0); });
}

}  // namespace

LocalSeamLevellingSummary levelSeamsLocally(TexturedMesh& textured, const LocalSeamLevellingOptions& options) {
  LocalSeamLevellingSummary summary;
  const WeldedModel welded = weldModel(textured);
  // Per page: each face's chart, each chart's inside texels.
  std::vector<std::vector<std::vector<std::uint32_t>>> charts(textured.pages.size());
  std::vector<std::vector<int>> chart_of_face(textured.pages.size());
  std::vector<std::vector<ChartMask>> masks(textured.pages.size());
  std::vector<std::vector<SeamTargets>> targets(textured.pages.size());
  for (size_t p = 0; p < textured.pages.size(); ++p) {
    charts[p] = chartsOfPage(textured.pages[p]);
    chart_of_face[p].assign(textured.pages[p].faces.size(), -1);
    masks[p].resize(charts[p].size());
    targets[p].resize(charts[p].size());
    for (size_t c = 0; c < charts[p].size(); ++c) {
      for (const std::uint32_t f : charts[p][c]) chart_of_face[p][f] = static_cast<int>(c);
    }
#pragma omp parallel for schedule(dynamic, 16)
    for (long c = 0; c < static_cast<long>(charts[p].size()); ++c) masks[p][c] = maskOfChart(textured.pages[p], charts[p][c]);
  }
  // Along each seam, every half texel: both charts' colours there, and
  // their mean the target of each side's nearest inside texel.
  for (const SeamEdge& seam : seamEdges(textured, welded)) {
    const SeamEdge::Side* sides[2] = {&seam.one, &seam.other};
    Eigen::Vector2f start[2], end[2], opposite[2];
    double length = 0;
    for (int s = 0; s < 2; ++s) {
      start[s] = cornerUv(textured, welded, sides[s]->face, sides[s]->start);
      end[s] = cornerUv(textured, welded, sides[s]->face, sides[s]->end);
      opposite[s] = cornerUv(textured, welded, sides[s]->face, 3 - sides[s]->start - sides[s]->end);
      const TexturePage& page = textured.pages[welded.page[sides[s]->face]];
      length = std::max(length, (texelCentred(page, end[s]) - texelCentred(page, start[s])).norm());
    }
    const int samples = std::max(2, static_cast<int>(std::ceil(2 * length)));
    for (int k = 0; k <= samples; ++k) {
      const float t = static_cast<float>(k) / samples;
      std::optional<Eigen::Vector3f> colour[2];
      for (int s = 0; s < 2; ++s) {
        colour[s] = pageColourAt(textured.pages[welded.page[sides[s]->face]].image, start[s] + t * (end[s] - start[s]));
      }
      if (!colour[0] || !colour[1]) continue;
      const Eigen::Vector3d mean = 0.5 * (*colour[0] + *colour[1]).cast<double>();
      for (int s = 0; s < 2; ++s) {
        const int page = welded.page[sides[s]->face];
        const int chart = chart_of_face[page][welded.face_in_page[sides[s]->face]];
        const ChartMask& mask = masks[page][chart];
        // The texel half a texel inside this side's face from the edge.
        const TexturePage& texture = textured.pages[page];
        const std::optional<Eigen::Vector2d> texel =
            halfATexelInside(texelCentred(texture, start[s] + t * (end[s] - start[s])),
                             texelCentred(texture, end[s]) - texelCentred(texture, start[s]),
                             texelCentred(texture, opposite[s]));
        if (!texel) continue;
        const int x = static_cast<int>(std::lround(texel->x())) - mask.x0;
        const int y = static_cast<int>(std::lround(texel->y())) - mask.y0;
        if (x < 0 || y < 0 || x >= mask.width || y >= mask.height) continue;
        const size_t i = static_cast<size_t>(y) * mask.width + x;
        if (!mask.inside[i]) continue;
        SeamTarget& target = targets[page][chart][i];
        target.sum += mean;
        ++target.count;
      }
    }
  }
  for (size_t p = 0; p < textured.pages.size(); ++p) {
    std::vector<LocalSeamLevellingSummary> of_chart(charts[p].size());
#pragma omp parallel for schedule(dynamic, 4)
    for (long c = 0; c < static_cast<long>(charts[p].size()); ++c) {
      // Charts' rectangles do not overlap: threads write apart.
      levelChart(textured.pages[p], charts[p][c], targets[p][c], masks[p][c], textured.padding_px, options, of_chart[c]);
    }
    for (const LocalSeamLevellingSummary& chart : of_chart) {
      summary.seam_texels += chart.seam_texels;
      summary.strip_texels += chart.strip_texels;
      summary.mean_change += chart.mean_change;
    }
  }
  summary.mean_change = summary.strip_texels ? summary.mean_change / (3.0 * summary.strip_texels) : 0;
  return summary;
}

}  // namespace hullmap
