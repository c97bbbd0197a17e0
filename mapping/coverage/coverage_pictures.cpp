// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/coverage_pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <opencv2/imgproc.hpp>

#include "dataset/image_file.h"

namespace hullmap {
namespace {

const cv::Vec3b kNoSurfaceColour(215, 215, 215), kImagedColour(240, 215, 185), kUnseenColour(0, 0, 0);
const cv::Scalar kInk(0, 0, 0), kGridInk(150, 150, 150);

void text(cv::Mat3b& canvas, const std::string& words, cv::Point at, double size = 0.45,
          const cv::Scalar& colour = kInk) {
  cv::putText(canvas, words, at, cv::FONT_HERSHEY_SIMPLEX, size, colour, 1, cv::LINE_AA);
}

std::string format(const char* pattern, double value) {
  char words[256];
  std::snprintf(words, sizeof words, pattern, value);
  return words;
}

// The turbo colour of a value in [0, 1].
cv::Vec3b turbo(double fraction) {
  static const cv::Mat3b table = [] {
    cv::Mat1b ramp(1, 256);
    for (int i = 0; i < 256; ++i) ramp(0, i) = static_cast<unsigned char>(i);
    cv::Mat3b colours;
    cv::applyColorMap(ramp, colours, cv::COLORMAP_TURBO);
    return colours;
  }();
  return table(0, static_cast<int>(std::lround(255 * std::clamp(fraction, 0.0, 1.0))));
}

// A round step for axis ticks, about a fifth of the span or less.
double tickStep(double span) {
  const double step = std::pow(10.0, std::floor(std::log10(std::max(span, 1e-9) / 2)));
  return span / step > 10 ? 5 * step : (span / step > 4 ? 2 * step : step);
}

// One panel of the map: cells coloured by `colour_of`, scaled by `scale`
// pixels a cell, at `origin` on the canvas, with its axes, the 1 m grid,
// the gaps outlined and numbered, a title and a colour bar.
struct MapPanel {
  const CoverageMap& map;
  const SurfaceFrame& frame;
  double scale;
  cv::Point origin;
};

void drawPanel(cv::Mat3b& canvas, const MapPanel& panel, const std::function<cv::Vec3b(int, int)>& colour_of,
               const CoverageGaps& gaps, const cv::Scalar& gap_colour, const std::string& title,
               const std::string& low_label, const std::string& high_label) {
  const CoverageMap& map = panel.map;
  const int width = static_cast<int>(std::lround(map.state.cols * panel.scale));
  const int height = static_cast<int>(std::lround(map.state.rows * panel.scale));
  cv::Mat3b cells(map.state.rows, map.state.cols);
  for (int r = 0; r < cells.rows; ++r) {
    for (int c = 0; c < cells.cols; ++c) cells(r, c) = colour_of(r, c);
  }
  cv::Mat3b scaled;
  cv::resize(cells, scaled, {width, height}, 0, 0, cv::INTER_NEAREST);
  // The gaps' outlines, drawn on the scaled picture so that they stay one pixel wide.
  if (!gaps.label.empty()) {
    cv::Mat1i label;
    cv::resize(gaps.label, label, {width, height}, 0, 0, cv::INTER_NEAREST);
    for (int r = 0; r < height; ++r) {
      for (int c = 0; c < width; ++c) {
        const int here = label(r, c);
        if (here == 0) continue;
        const bool edge = r == 0 || c == 0 || r + 1 == height || c + 1 == width || label(r - 1, c) != here ||
                          label(r + 1, c) != here || label(r, c - 1) != here || label(r, c + 1) != here;
        if (edge) scaled(r, c) = cv::Vec3b(gap_colour[0], gap_colour[1], gap_colour[2]);
      }
    }
  }
  scaled.copyTo(canvas(cv::Rect(panel.origin, scaled.size())));
  const auto to_canvas = [&](const Eigen::Vector2d& surface) {
    const Eigen::Vector2d cell = (surface - map.low) / map.cell_m * panel.scale;
    return cv::Point(panel.origin.x + static_cast<int>(std::lround(cell.x())),
                     panel.origin.y + static_cast<int>(std::lround(cell.y())));
  };
  const Eigen::Vector2d high = map.low + map.cell_m * Eigen::Vector2d(map.state.cols, map.state.rows);
  // The 1 m region grid and the axes' ticks.
  for (double x = std::ceil(map.low.x()); x < high.x(); x += 1) {
    cv::line(canvas, to_canvas({x, map.low.y()}), to_canvas({x, high.y()}), kGridInk, 1);
  }
  for (double y = std::ceil(map.low.y()); y < high.y(); y += 1) {
    cv::line(canvas, to_canvas({map.low.x(), y}), to_canvas({high.x(), y}), kGridInk, 1);
  }
  const double along_step = tickStep(high.x() - map.low.x()), down_step = tickStep(high.y() - map.low.y());
  for (double x = std::ceil(map.low.x() / along_step) * along_step; x <= high.x(); x += along_step) {
    const cv::Point at = to_canvas({x, high.y()});
    cv::line(canvas, at, at + cv::Point(0, 5), kInk, 1);
    text(canvas, format("%.4g", x), at + cv::Point(-10, 20), 0.4);
  }
  for (double y = std::ceil(map.low.y() / down_step) * down_step; y <= high.y(); y += down_step) {
    const cv::Point at = to_canvas({map.low.x(), y});
    cv::line(canvas, at, at - cv::Point(5, 0), kInk, 1);
    text(canvas, format("%.4g", y), at + cv::Point(-45, 5), 0.4);
  }
  cv::rectangle(canvas, cv::Rect(panel.origin, scaled.size()), kInk, 1);
  text(canvas, title, panel.origin + cv::Point(0, -12), 0.5);
  text(canvas, std::string(panel.frame.alongName()) + " (m)", panel.origin + cv::Point(width / 2, height + 38), 0.45);
  text(canvas, std::string(panel.frame.downName()) + " (m)", panel.origin + cv::Point(-48, -4), 0.45);
  // The twenty largest gaps' numbers, at their centres.
  for (size_t g = 0; g < std::min<size_t>(gaps.gaps.size(), 20); ++g) {
    text(canvas, std::to_string(gaps.gaps[g].number), to_canvas(gaps.gaps[g].inside) + cv::Point(-4, 4), 0.45,
         gap_colour);
  }
  // The colour bar, right of the panel.
  const int bar_left = panel.origin.x + width + 20, bar_top = panel.origin.y, bar_height = std::max(height, 60);
  for (int r = 0; r < bar_height; ++r) {
    const cv::Vec3b colour = turbo(1.0 - r / static_cast<double>(bar_height - 1));
    cv::line(canvas, {bar_left, bar_top + r}, {bar_left + 16, bar_top + r}, cv::Scalar(colour[0], colour[1], colour[2]));
  }
  text(canvas, high_label, {bar_left + 20, bar_top + 10}, 0.4);
  text(canvas, low_label, {bar_left + 20, bar_top + bar_height}, 0.4);
}

}  // namespace

void writeCoverageMapPng(const std::string& path, const CoverageMap& map, const CoverageGaps& unseen,
                         const CoverageGaps& not_seen_well, const SurfaceFrame& frame,
                         const CoverageThresholds& thresholds) {
  constexpr int kMapWidth = 1400, kLeft = 70, kTop = 60, kGapBetween = 90, kRight = 140;
  const double scale = std::min(kMapWidth / static_cast<double>(map.state.cols), 600.0 / map.state.rows);
  const int height = static_cast<int>(std::lround(map.state.rows * scale));
  const int width = static_cast<int>(std::lround(map.state.cols * scale));
  cv::Mat3b canvas(kTop + 2 * height + kGapBetween + 60, kLeft + width + kRight, cv::Vec3b(255, 255, 255));
  double most_views = 1;
  for (int r = 0; r < map.views.rows; ++r) {
    for (int c = 0; c < map.views.cols; ++c) most_views = std::max<double>(most_views, map.views(r, c));
  }
  const auto background = [&](int r, int c, cv::Vec3b* colour) {
    const auto state = static_cast<CellState>(map.state(r, c));
    if (state == CellState::kNoSurface) *colour = !map.imaged.empty() && map.imaged(r, c) > 0 ? kImagedColour : kNoSurfaceColour;
    else if (state == CellState::kUnseen) *colour = kUnseenColour;
    else return false;
    return true;
  };
  drawPanel(
      canvas, {map, frame, scale, {kLeft, kTop}},
      [&](int r, int c) {
        cv::Vec3b colour;
        if (background(r, c, &colour)) return colour;
        return turbo((map.views(r, c) - 1) / std::max(most_views - 1, 1.0));
      },
      unseen, {255, 0, 255},
      map.imaged.empty() ? "views per part of the hull (black: seen by none; grey: no surface; magenta: gaps, numbered)"
                         : "views per part of the mesh (black: none; pale blue: imaged, no mesh; grey: not imaged; magenta: gaps)",
      "1", format("%.0f views", most_views));
  const double gsd_top_mm = 2000 * thresholds.gsd_m;
  drawPanel(
      canvas, {map, frame, scale, {kLeft, kTop + height + kGapBetween}},
      [&](int r, int c) {
        cv::Vec3b colour;
        if (background(r, c, &colour)) return colour;
        return turbo(1000 * map.gsd_m(r, c) / gsd_top_mm);
      },
      not_seen_well, {255, 255, 255},
      format("finest GSD, mm per pixel (white: gaps not seen at <= %.2f mm", 1000 * thresholds.gsd_m) +
          format(" and <= %.0f deg, numbered)", thresholds.max_angle_rad * 180 / M_PI),
      "0 mm", format(">= %.2f mm", gsd_top_mm));
  writeImageFile(path, canvas, ExistingFile::kKeep);
}

namespace {

// A plain chart: a frame, a title, and the two axes' end labels.
struct Chart {
  cv::Mat3b canvas = cv::Mat3b(420, 760, cv::Vec3b(255, 255, 255));
  cv::Rect plot{80, 50, 640, 300};
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;

  cv::Point at(double x, double y) const {
    return {plot.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * plot.width)),
            plot.y + plot.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * plot.height))};
  }
  void frame(const std::string& title, const std::string& x_label, const std::string& y_label) {
    cv::rectangle(canvas, plot, kInk, 1);
    text(canvas, title, {10, 25}, 0.5);
    text(canvas, x_label, {plot.x + plot.width / 2 - 60, plot.y + plot.height + 45});
    text(canvas, y_label, {5, plot.y - 10});
    for (double x = std::ceil(x0 / tickStep(x1 - x0)) * tickStep(x1 - x0); x <= x1 + 1e-9; x += tickStep(x1 - x0)) {
      cv::line(canvas, at(x, y0), at(x, y0) + cv::Point(0, 5), kInk, 1);
      text(canvas, format("%.3g", x), at(x, y0) + cv::Point(-12, 22), 0.4);
    }
    for (double y = std::ceil(y0 / tickStep(y1 - y0)) * tickStep(y1 - y0); y <= y1 + 1e-9; y += tickStep(y1 - y0)) {
      cv::line(canvas, at(x0, y), at(x0, y) - cv::Point(5, 0), kInk, 1);
      text(canvas, format("%.3g", y), at(x0, y) + cv::Point(-60, 5), 0.4);
    }
  }
};

}  // namespace

void writeGsdHistogramPng(const std::string& path, const std::vector<FaceCoverage>& coverage,
                          const std::vector<double>& face_area_m2, const CoverageThresholds& thresholds) {
  constexpr double kBinMm = 0.05;
  // Up to twice the threshold, or further where more than 1 % of the area
  // lies beyond; the few faces seen only at a grazing angle beyond that
  // go in the last bin.
  std::vector<std::pair<double, double>> gsd_area;
  double seen_area = 0;
  for (size_t f = 0; f < coverage.size(); ++f) {
    if (coverage[f].views == 0) continue;
    gsd_area.emplace_back(1000 * coverage[f].best_gsd_m, face_area_m2[f]);
    seen_area += face_area_m2[f];
  }
  std::sort(gsd_area.begin(), gsd_area.end());
  double below = 0, p99_mm = 0;
  for (const auto& [gsd_mm, area] : gsd_area) {
    below += area;
    p99_mm = gsd_mm;
    if (below >= 0.99 * seen_area) break;
  }
  const double top_mm = std::max(2000 * thresholds.gsd_m, 1.2 * p99_mm);
  std::vector<double> area_per_bin(static_cast<size_t>(std::ceil(top_mm / kBinMm)), 0.0);
  for (const auto& [gsd_mm, area] : gsd_area) {
    area_per_bin[std::min(area_per_bin.size() - 1, static_cast<size_t>(gsd_mm / kBinMm))] += area;
  }
  Chart chart;
  chart.x1 = kBinMm * area_per_bin.size();
  chart.y1 = std::max(1e-6, 1.1 * *std::max_element(area_per_bin.begin(), area_per_bin.end()));
  for (size_t b = 0; b < area_per_bin.size(); ++b) {
    cv::rectangle(chart.canvas, chart.at(b * kBinMm, 0), chart.at((b + 1) * kBinMm, area_per_bin[b]),
                  cv::Scalar(180, 110, 30), cv::FILLED);
  }
  const double threshold_mm = 1000 * thresholds.gsd_m;
  cv::line(chart.canvas, chart.at(threshold_mm, 0), chart.at(threshold_mm, chart.y1), {0, 0, 220}, 2);
  text(chart.canvas, format("--gsd-mm %.2f", threshold_mm), chart.at(threshold_mm, chart.y1) + cv::Point(6, 15), 0.45,
       {0, 0, 220});
  chart.frame("area seen, by the finest ground sample distance of each face (bins of 0.05 mm; the last: and coarser)",
              "ground sample distance (mm per pixel)", "area (m^2)");
  writeImageFile(path, chart.canvas, ExistingFile::kKeep);
}

CoverageOverTime coverageOverTime(const std::vector<FaceCoverage>& coverage, const std::vector<double>& face_area_m2,
                                  const std::vector<double>& frame_time_s) {
  CoverageOverTime series;
  series.time_s = frame_time_s;
  std::sort(series.time_s.begin(), series.time_s.end());
  series.area_seen_m2.assign(series.time_s.size(), 0.0);
  series.area_seen_well_m2.assign(series.time_s.size(), 0.0);
  // Each face's area counts from the first frame at or after it was first seen.
  const auto add_from = [&](double time, double area, std::vector<double>& areas) {
    if (!std::isfinite(time)) return;
    const auto k = std::lower_bound(series.time_s.begin(), series.time_s.end(), time) - series.time_s.begin();
    if (k < static_cast<long>(areas.size())) areas[k] += area;
  };
  for (size_t f = 0; f < coverage.size(); ++f) {
    add_from(coverage[f].first_seen_s, face_area_m2[f], series.area_seen_m2);
    add_from(coverage[f].first_seen_well_s, face_area_m2[f], series.area_seen_well_m2);
  }
  std::partial_sum(series.area_seen_m2.begin(), series.area_seen_m2.end(), series.area_seen_m2.begin());
  std::partial_sum(series.area_seen_well_m2.begin(), series.area_seen_well_m2.end(), series.area_seen_well_m2.begin());
  return series;
}

void writeCoverageOverTimePng(const std::string& path, const CoverageOverTime& series, double total_area_m2) {
  Chart chart;
  chart.x0 = series.time_s.empty() ? 0 : series.time_s.front();
  chart.x1 = series.time_s.empty() ? 1 : std::max(series.time_s.back(), chart.x0 + 1e-3);
  chart.y1 = std::max(total_area_m2, 1e-6);
  const auto curve = [&](const std::vector<double>& areas, const cv::Scalar& colour) {
    std::vector<cv::Point> points;
    for (size_t k = 0; k < areas.size(); ++k) points.push_back(chart.at(series.time_s[k], areas[k]));
    cv::polylines(chart.canvas, points, false, colour, 2, cv::LINE_AA);
  };
  curve(series.area_seen_m2, {180, 110, 30});
  curve(series.area_seen_well_m2, {0, 150, 0});
  chart.frame("area of the mesh seen by the frames so far: blue by one view or more, green seen well",
              "dive time (s)", "area (m^2)");
  writeImageFile(path, chart.canvas, ExistingFile::kKeep);
}

}  // namespace hullmap
