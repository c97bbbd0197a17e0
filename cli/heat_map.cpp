// SPDX-License-Identifier: GPL-3.0-or-later
#include "heat_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/image_codecs.h"

namespace hullmap::cli {

namespace {

struct ColourRange {
  float lowest = 0, highest = 0;
};

// The values at the colour map's two ends.
ColourRange colourRange(const std::vector<float>& values, HeatMapScale scale) {
  std::vector<float> finite;
  for (float value : values) {
    if (std::isfinite(value)) finite.push_back(value);
  }
  if (finite.empty()) return {};
  if (scale == HeatMapScale::kFromZero) return {0, std::max(0.0f, *std::max_element(finite.begin(), finite.end()))};
  auto percentile = [&](double fraction) {
    const auto at = finite.begin() + static_cast<long>(fraction * (finite.size() - 1));
    std::nth_element(finite.begin(), at, finite.end());
    return *at;
  };
  return {percentile(0.05), percentile(0.95)};  // a braced list is evaluated left to right
}

std::string valueText(float value, const std::string& unit) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3g %s", value, unit.c_str());
  return text;
}

}  // namespace

void writeHeatMapPng(const std::string& path, const ImageField& field, const std::string& title,
                     const std::string& unit, ExistingFile existing, HeatMapScale scale_kind) {
  const ColourRange range = colourRange(field.values, scale_kind);
  const float span = range.highest - range.lowest;
  const float scale = span > 0 ? 255.0f / span : 0.0f;
  cv::Mat1b levels(field.rows, field.columns);
  cv::Mat1b missing(field.rows, field.columns);
  for (int r = 0; r < field.rows; ++r) {
    for (int c = 0; c < field.columns; ++c) {
      const float value = field.values[static_cast<size_t>(r) * field.columns + c];
      missing(r, c) = std::isfinite(value) ? 0 : 255;
      levels(r, c) = std::isfinite(value) ? cv::saturate_cast<uchar>((value - range.lowest) * scale) : 0;
    }
  }
  // One output pixel per two image pixels: big enough to read, small enough to mail.
  const int factor = std::max(1, field.step_px / 2);
  cv::Mat map;
  cv::applyColorMap(levels, map, cv::COLORMAP_TURBO);
  map.setTo(cv::Scalar(0, 0, 0), missing);
  cv::resize(map, map, cv::Size(), factor, factor, cv::INTER_NEAREST);

  constexpr int kHeader = 40, kFooter = 56;
  cv::Mat canvas(map.rows + kHeader + kFooter, std::max(map.cols, 400), CV_8UC3, cv::Scalar(255, 255, 255));
  map.copyTo(canvas(cv::Rect(0, kHeader, map.cols, map.rows)));
  cv::putText(canvas, title, {8, 26}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  // Scale bar: the colour map from its lowest value to its highest.
  const int bar_top = kHeader + map.rows + 10, bar_width = canvas.cols - 120;
  // (One colour map call for the whole bar: a call per column built its
  // lookup table a thousand times, a third of a second per picture.)
  cv::Mat1b bar_levels(1, bar_width);
  for (int x = 0; x < bar_width; ++x) bar_levels(0, x) = static_cast<uchar>(255.0 * x / std::max(1, bar_width - 1));
  cv::Mat bar;
  cv::applyColorMap(bar_levels, bar, cv::COLORMAP_TURBO);
  cv::Mat bar_area = canvas(cv::Rect(8, bar_top, bar_width, 15));
  cv::repeat(bar, bar_area.rows, 1, bar_area);
  const std::string lowest_text = scale_kind == HeatMapScale::kFromZero ? "0" : valueText(range.lowest, unit);
  cv::putText(canvas, lowest_text, {8, bar_top + 34}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(canvas, valueText(range.highest, unit), {bar_width - 40, bar_top + 34}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              {0, 0, 0}, 1, cv::LINE_AA);

  writeFileAtomically(path, encodePng(canvas, PngContent::kChart), existing);
}

}  // namespace hullmap::cli
