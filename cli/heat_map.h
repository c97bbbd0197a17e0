// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "core/atomic_file.h"

namespace hullmap::cli {

// A scalar field over the image, sampled on a regular grid of pixels;
// NaN where there is no value.
struct ImageField {
  int columns = 0, rows = 0;
  int step_px = 1;  // grid spacing in image pixels
  std::vector<float> values;  // row-major
};

// Where the colour map's ends lie.
enum class HeatMapScale {
  kFromZero,  // 0 to the field's maximum: errors and offsets, where 0 is the goal
  kOwnRange,  // the field's own range, its 5th to 95th percentile: depth, where
              // a hull at 0.6 m with a few percent of wild matches out to 3 m
              // would otherwise be one flat blue (the 99th percentile of a
              // tiny dive's frame lies at 1.8 m)
};

// Writes the field as a colour PNG (turbo colour map, black where NaN) with
// a title and a scale bar labelled with the values at its two ends
// (values beyond them take the end colours), atomically.
void writeHeatMapPng(const std::string& path, const ImageField& field, const std::string& title,
                     const std::string& unit, ExistingFile existing, HeatMapScale scale = HeatMapScale::kFromZero);

}  // namespace hullmap::cli
