// SPDX-License-Identifier: GPL-3.0-or-later
#include "levelling/seam_levelling.h"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <set>

#include "atlas/chart_raster.h"
#include "atlas/page_sampling.h"
#include "atlas/welded_model.h"
#include "levelling/page_charts.h"
#include "restoration/channel_sampling.h"

namespace hullmap {
namespace {

// Adds each texel of a chart its face's offsets interpolated at its
// barycentric coordinates (clamped to the face in the padding).
void applyOffsets(TexturePage& page, const std::vector<std::uint32_t>& chart, const std::vector<Eigen::Vector3d>& offset,
                  size_t first_unknown, int padding) {
  const ChartRaster raster = rasterOfChart(page, chart, padding);
  const int x0 = raster.x0, y0 = raster.y0, width = raster.width, height = raster.height;
  const std::vector<TexelFace>& texels = raster.texels;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const TexelFace& texel = texels[static_cast<size_t>(y) * width + x];
      if (!texel.found) continue;
      Eigen::Vector3d bary = texel.bary.cwiseMax(0.0);
      bary /= bary.sum();
      Eigen::Vector3d shift = Eigen::Vector3d::Zero();
      for (int i = 0; i < 3; ++i) shift += bary[i] * offset[first_unknown + page.faces[chart[texel.triangle]][i]];
      cv::Vec3b& colour = page.image(y0 + y, x0 + x);
      for (int c = 0; c < 3; ++c) colour[c] = toByte(static_cast<float>(colour[c] + shift[c]));
    }
  }
}

}  // namespace

SeamLevellingSummary levelSeams(TexturedMesh& textured, const SeamLevellingOptions& options) {
  SeamLevellingSummary summary;
  // One unknown per page vertex (a chart's vertex), page after page.
  std::vector<size_t> first_unknown(textured.pages.size() + 1, 0);
  for (size_t p = 0; p < textured.pages.size(); ++p) first_unknown[p + 1] = first_unknown[p] + textured.pages[p].positions.size();
  const size_t unknowns = first_unknown.back();
  summary.unknowns = unknowns;
  if (unknowns == 0) return summary;
  const WeldedModel welded = weldModel(textured);
  const auto unknown = [&](const SeamEdge::Side& side, int corner) {
    const int page = welded.page[side.face];
    return first_unknown[page] + textured.pages[page].faces[welded.face_in_page[side.face]][corner];
  };

  // Each seam vertex's colour in its chart: the mean of the chart's
  // texels along its seams, each sample to the nearer end.
  std::vector<Eigen::Vector3d> colour_sum(unknowns, Eigen::Vector3d::Zero());
  std::vector<int> colour_count(unknowns, 0);
  std::set<std::pair<size_t, size_t>> seam_pairs;
  const std::vector<SeamEdge> seams = seamEdges(textured, welded);
  for (const SeamEdge& seam : seams) {
    const TexturePage& one = textured.pages[welded.page[seam.one.face]];
    const TexturePage& other = textured.pages[welded.page[seam.other.face]];
    const Eigen::Vector2f one_start = cornerUv(textured, welded, seam.one.face, seam.one.start);
    const Eigen::Vector2f one_end = cornerUv(textured, welded, seam.one.face, seam.one.end);
    const Eigen::Vector2f other_start = cornerUv(textured, welded, seam.other.face, seam.other.start);
    const Eigen::Vector2f other_end = cornerUv(textured, welded, seam.other.face, seam.other.end);
    const double texels = std::max(
        (texelCentred(one, one_end) - texelCentred(one, one_start)).norm(),
        (texelCentred(other, other_end) - texelCentred(other, other_start)).norm());
    const int samples = std::max(2, static_cast<int>(std::ceil(texels)));
    const size_t ends[2][2] = {{unknown(seam.one, seam.one.start), unknown(seam.other, seam.other.start)},
                               {unknown(seam.one, seam.one.end), unknown(seam.other, seam.other.end)}};
    for (int k = 0; k < samples; ++k) {
      const float t = (k + 0.5f) / samples;
      const std::optional<Eigen::Vector3f> a = pageColourAt(one.image, one_start + t * (one_end - one_start));
      const std::optional<Eigen::Vector3f> b = pageColourAt(other.image, other_start + t * (other_end - other_start));
      if (!a || !b) continue;
      const size_t* end = ends[t < 0.5f ? 0 : 1];
      colour_sum[end[0]] += a->cast<double>();
      colour_sum[end[1]] += b->cast<double>();
      ++colour_count[end[0]];
      ++colour_count[end[1]];
    }
    for (const auto& end : ends) seam_pairs.emplace(std::min(end[0], end[1]), std::max(end[0], end[1]));
  }

  // The normal equations: one matrix for the three channels.
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(static_cast<Eigen::Index>(unknowns), 3);
  const auto couple = [&](size_t a, size_t b, double weight) {
    entries.emplace_back(a, a, weight);
    entries.emplace_back(b, b, weight);
    entries.emplace_back(a, b, -weight);
    entries.emplace_back(b, a, -weight);
  };
  std::vector<bool> on_seam(unknowns, false);
  for (const auto& [a, b] : seam_pairs) {
    if (colour_count[a] == 0 || colour_count[b] == 0) continue;
    const Eigen::Vector3d step = colour_sum[b] / colour_count[b] - colour_sum[a] / colour_count[a];
    couple(a, b, 1.0);
    rhs.row(a) += step.transpose();
    rhs.row(b) -= step.transpose();
    on_seam[a] = on_seam[b] = true;
  }
  summary.seam_vertices = std::count(on_seam.begin(), on_seam.end(), true);
  for (size_t p = 0; p < textured.pages.size(); ++p) {
    for (const auto& face : textured.pages[p].faces) {
      // Per face edge: an edge inside a chart is coupled from both its faces, twice as firmly as one on its border.
      for (int i = 0; i < 3; ++i) couple(first_unknown[p] + face[i], first_unknown[p] + face[(i + 1) % 3], options.smoothness);
    }
  }
  for (size_t u = 0; u < unknowns; ++u) entries.emplace_back(u, u, options.tikhonov);
  Eigen::SparseMatrix<double> normal(static_cast<Eigen::Index>(unknowns), static_cast<Eigen::Index>(unknowns));
  normal.setFromTriplets(entries.begin(), entries.end());
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper> solver;
  solver.setTolerance(1e-6);
  solver.compute(normal);
  std::vector<Eigen::Vector3d> offset(unknowns);
  for (int c = 0; c < 3; ++c) {
    const Eigen::VectorXd solution = solver.solve(rhs.col(c));
    summary.iterations = std::max(summary.iterations, static_cast<int>(solver.iterations()));
    summary.converged = summary.converged && solver.info() == Eigen::Success;
    for (size_t u = 0; u < unknowns; ++u) offset[u][c] = solution[static_cast<Eigen::Index>(u)];
  }
  double offset_sum = 0;
  for (const Eigen::Vector3d& o : offset) offset_sum += o.cwiseAbs().sum();
  summary.mean_offset = offset_sum / (3.0 * unknowns);

  for (size_t p = 0; p < textured.pages.size(); ++p) {
    const std::vector<std::vector<std::uint32_t>> charts = chartsOfPage(textured.pages[p]);
#pragma omp parallel for schedule(dynamic, 16)
    for (long c = 0; c < static_cast<long>(charts.size()); ++c) {
      // Charts' rectangles do not overlap: threads write apart.
      applyOffsets(textured.pages[p], charts[c], offset, first_unknown[p], textured.padding_px);
    }
  }
  return summary;
}

}  // namespace hullmap
