// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace hullmap {

// The middle value, or the mean of the two middle ones; NaN for none. In
// linear time (a partial sort), for the millions of distances of a surface.
template <typename T>
double median(std::vector<T> values) {
  if (values.empty()) return NAN;
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + middle, values.end());
  if (values.size() % 2 == 1) return values[middle];
  const T lower = *std::max_element(values.begin(), values.begin() + middle);
  return 0.5 * (static_cast<double>(lower) + static_cast<double>(values[middle]));
}

// Which of these RMS residuals (one per image or pair) are outliers: above
// both `factor` x the median and the median plus three robust standard
// deviations (1.4826 x the median absolute deviation), so that a set of
// uniformly good images loses none of them.
inline std::vector<bool> outliersAmong(const std::vector<double>& rms, double factor) {
  const double middle = median(rms);
  std::vector<double> deviations;
  for (double value : rms) deviations.push_back(std::abs(value - middle));
  const double threshold = std::max(factor * middle, middle + 3 * 1.4826 * median(deviations));
  std::vector<bool> outliers;
  for (double value : rms) outliers.push_back(value > threshold);
  return outliers;
}

}  // namespace hullmap
