// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>

#include "camera/lens.h"
#include "heat_map.h"

namespace hullmap::cli {

// A quantity over the image (a pixel shift, a 3D error): its value at the
// principal point, at the middle of the right edge and at the bottom-right
// corner, its mean and maximum over an 8-pixel grid, and that grid as a map.
// NaN where it has no value (no sample there).
struct ImageStatistics {
  double centre = 0, edge = 0, corner = 0, mean = 0, max = 0;
  int samples = 0;
  ImageField map;
};

ImageStatistics statisticsOverImage(
    const ImageSize& size, const Eigen::Vector2d& principal_point,
    const std::function<std::optional<double>(const Eigen::Vector2d&)>& value_at);

// Whether every statistic is a finite number: the centre, the edge and the
// corner each had a value, and so did some of the grid. A report of a
// quantity that is not (a lens whose distortion folds back inside the
// image sees nothing at its corners) must not print NaN as a result.
bool finiteEverywhere(const ImageStatistics& statistics);

// {"centre": .., "edge": .., "corner": .., "mean": .., "max": .., "samples": ..},
// each name followed by `unit` (e.g. "centre_px"); null where NaN.
nlohmann::json toJson(const ImageStatistics& statistics, const std::string& unit);

}  // namespace hullmap::cli
