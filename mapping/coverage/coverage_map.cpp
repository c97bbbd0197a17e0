// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/coverage_map.h"

#include <algorithm>
#include <array>
#include <numeric>
#include <opencv2/imgproc.hpp>

namespace hullmap {
namespace {

CellState stateOf(const FaceCoverage& face) {
  if (face.views_well > 0) return CellState::kSeenWell;
  return face.views > 0 ? CellState::kSeen : CellState::kUnseen;
}

// OpenCV's fixed-point polygon coordinates: 8 fractional bits.
constexpr int kShift = 8;

}  // namespace

CoverageMap unrollCoverage(const TriangleMesh& mesh, const std::vector<FaceCoverage>& coverage,
                           const std::vector<Eigen::Vector2d>& surface,
                           const std::vector<std::vector<Eigen::Vector2d>>& footprints, double cell_m,
                           double max_cells) {
  Eigen::Vector2d low(INFINITY, INFINITY), high(-INFINITY, -INFINITY);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (coverage[f].views == 0) continue;
    for (const std::uint32_t v : mesh.faces[f]) {
      low = low.cwiseMin(surface[v]);
      high = high.cwiseMax(surface[v]);
    }
  }
  CoverageMap map;
  if (!(low.x() <= high.x())) return map;
  for (const std::vector<Eigen::Vector2d>& footprint : footprints) {
    for (const Eigen::Vector2d& corner : footprint) {
      low = low.cwiseMin(corner);
      high = high.cwiseMax(corner);
    }
  }
  const Eigen::Vector2d extent = high - low;
  map.cell_m = std::max(cell_m, std::sqrt(extent.x() * extent.y() / max_cells));
  map.low = low;
  const int columns = std::max(1, static_cast<int>(std::ceil(extent.x() / map.cell_m)));
  const int rows = std::max(1, static_cast<int>(std::ceil(extent.y() / map.cell_m)));
  map.state = cv::Mat1b(rows, columns, static_cast<unsigned char>(CellState::kNoSurface));
  map.views = cv::Mat1w(rows, columns, std::uint16_t{0});
  map.gsd_m = cv::Mat1f(rows, columns, std::numeric_limits<float>::quiet_NaN());

  // Cell c spans [c, c + 1) cells; OpenCV's pixel c is centred on c.
  const auto to_cells = [&](const Eigen::Vector2d& at) {
    const Eigen::Vector2d cell = (at - low) / map.cell_m - Eigen::Vector2d(0.5, 0.5);
    return cv::Point(static_cast<int>(std::lround(cell.x() * (1 << kShift))),
                     static_cast<int>(std::lround(cell.y() * (1 << kShift))));
  };
  const auto triangle = [&](size_t f) {
    std::array<cv::Point, 3> corners;
    for (int i = 0; i < 3; ++i) corners[i] = to_cells(surface[mesh.faces[f][i]]);
    return corners;
  };
  if (!footprints.empty()) {
    map.imaged = cv::Mat1w(rows, columns, std::uint16_t{0});
    cv::Mat1w one(rows, columns);
    for (const std::vector<Eigen::Vector2d>& footprint : footprints) {
      if (footprint.empty()) continue;
      std::vector<cv::Point> polygon;
      for (const Eigen::Vector2d& corner : footprint) polygon.push_back(to_cells(corner));
      one.setTo(0);
      cv::fillPoly(one, std::vector<std::vector<cv::Point>>{polygon}, 1, cv::LINE_8, kShift);
      map.imaged += one;
    }
  }
  // Each picture painted from the worst faces to the best, so that where
  // faces overlap in surface coordinates (relief, a fold) a cell shows
  // the best of them.
  std::vector<size_t> order(mesh.faces.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const auto rank = [&](size_t f) { return std::make_pair(stateOf(coverage[f]), coverage[f].views); };
    return rank(a) < rank(b);
  });
  for (const size_t f : order) {
    const std::array<cv::Point, 3> corners = triangle(f);
    cv::fillConvexPoly(map.state, corners.data(), 3, static_cast<int>(stateOf(coverage[f])), cv::LINE_8, kShift);
    cv::fillConvexPoly(map.views, corners.data(), 3, std::min(coverage[f].views, 65535), cv::LINE_8, kShift);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return coverage[a].best_gsd_m > coverage[b].best_gsd_m; });
  for (const size_t f : order) {
    if (coverage[f].views == 0) continue;
    const std::array<cv::Point, 3> corners = triangle(f);
    cv::fillConvexPoly(map.gsd_m, corners.data(), 3, coverage[f].best_gsd_m, cv::LINE_8, kShift);
  }
  return map;
}

namespace {

// The 4-connected regions of the cells `missing` marks, largest first.
CoverageGaps componentsOf(const CoverageMap& map, const cv::Mat1b& missing, const SurfaceFrame& frame) {
  CoverageGaps result;
  cv::Mat1i component;
  cv::Mat stats, centroids;
  const int count = cv::connectedComponentsWithStats(missing, component, stats, centroids, 4, CV_32S);
  const double cell_area = map.cell_m * map.cell_m;
  std::vector<int> labels(count > 0 ? count - 1 : 0);
  std::iota(labels.begin(), labels.end(), 1);  // 0 is the background
  // Largest first; ties by position, so that the numbering is reproducible.
  std::stable_sort(labels.begin(), labels.end(), [&](int a, int b) {
    return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA);
  });
  std::vector<int> number_of(count, 0);
  for (const int label : labels) {
    CoverageGap gap;
    gap.number = static_cast<int>(result.gaps.size()) + 1;
    number_of[label] = gap.number;
    gap.area_m2 = stats.at<int>(label, cv::CC_STAT_AREA) * cell_area;
    gap.centre = map.low + map.cell_m * Eigen::Vector2d(centroids.at<double>(label, 0) + 0.5,
                                                        centroids.at<double>(label, 1) + 0.5);
    const int left = stats.at<int>(label, cv::CC_STAT_LEFT), top = stats.at<int>(label, cv::CC_STAT_TOP);
    gap.low = map.low + map.cell_m * Eigen::Vector2d(left, top);
    gap.high = map.low + map.cell_m * Eigen::Vector2d(left + stats.at<int>(label, cv::CC_STAT_WIDTH),
                                                      top + stats.at<int>(label, cv::CC_STAT_HEIGHT));
    gap.region = frame.regionAt(gap.centre);
    result.gaps.push_back(gap);
  }
  result.label = cv::Mat1i(component.size(), 0);
  std::vector<double> nearest(result.gaps.size(), INFINITY);
  for (int r = 0; r < component.rows; ++r) {
    for (int c = 0; c < component.cols; ++c) {
      const int number = number_of[component(r, c)];
      result.label(r, c) = number;
      if (number == 0) continue;
      CoverageGap& gap = result.gaps[number - 1];
      if (!map.imaged.empty() && map.imaged(r, c) > 0) gap.area_imaged_m2 += cell_area;
      const Eigen::Vector2d cell = map.cellCentre(r, c);
      if ((cell - gap.centre).squaredNorm() < nearest[number - 1]) {
        nearest[number - 1] = (cell - gap.centre).squaredNorm();
        gap.inside = cell;
      }
    }
  }
  return result;
}

}  // namespace

CoverageGaps findGaps(const CoverageMap& map, CellState wanted, const SurfaceFrame& frame) {
  if (map.state.empty()) return {};
  return componentsOf(map, map.state < static_cast<unsigned char>(wanted), frame);
}

CoverageGaps findGapsNotImaged(const CoverageMap& map, const SurfaceFrame& frame) {
  if (map.imaged.empty()) return {};
  return componentsOf(map, map.imaged == 0, frame);
}

}  // namespace hullmap
