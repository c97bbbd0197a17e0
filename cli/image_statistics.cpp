// SPDX-License-Identifier: GPL-3.0-or-later
#include "image_statistics.h"

#include <cmath>
#include <nlohmann/json.hpp>

namespace hullmap::cli {

ImageStatistics statisticsOverImage(
    const ImageSize& size, const Eigen::Vector2d& principal_point,
    const std::function<std::optional<double>(const Eigen::Vector2d&)>& value_at) {
  ImageStatistics stats;
  stats.centre = value_at(principal_point).value_or(NAN);
  stats.edge = value_at({size.width - 0.5, principal_point.y()}).value_or(NAN);
  stats.corner = value_at({size.width - 0.5, size.height - 0.5}).value_or(NAN);
  constexpr int kStep = 8;
  stats.map.step_px = kStep;
  stats.map.columns = (size.width + kStep - 1) / kStep;
  stats.map.rows = (size.height + kStep - 1) / kStep;
  stats.map.values.assign(static_cast<size_t>(stats.map.columns) * stats.map.rows, NAN);
  double sum = 0;
  for (int row = 0; row < stats.map.rows; ++row) {
    for (int column = 0; column < stats.map.columns; ++column) {
      if (const std::optional<double> value = value_at({column * kStep, row * kStep})) {
        stats.map.values[static_cast<size_t>(row) * stats.map.columns + column] = static_cast<float>(*value);
        sum += *value;
        stats.max = std::max(stats.max, *value);
        ++stats.samples;
      }
    }
  }
  stats.mean = stats.samples > 0 ? sum / stats.samples : NAN;
  if (stats.samples == 0) stats.max = NAN;
  return stats;
}

bool finiteEverywhere(const ImageStatistics& s) {
  return s.samples > 0 && std::isfinite(s.centre) && std::isfinite(s.edge) && std::isfinite(s.corner) &&
         std::isfinite(s.mean) && std::isfinite(s.max);
}

nlohmann::json toJson(const ImageStatistics& s, const std::string& unit) {
  auto value = [](double x) -> nlohmann::json {
    if (std::isnan(x)) return nullptr;
    return x;
  };
  return {{"centre_" + unit, value(s.centre)}, {"edge_" + unit, value(s.edge)},
          {"corner_" + unit, value(s.corner)}, {"mean_" + unit, value(s.mean)},
          {"max_" + unit, value(s.max)},       {"samples", s.samples}};
}

}  // namespace hullmap::cli
