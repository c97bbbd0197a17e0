// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/fouling_estimate.h"

#include <algorithm>
#include <cmath>

namespace hullmap {
namespace {

constexpr int kBins = 100;  // chromaticity bins of 0.01

Eigen::Vector2d chromaticity(const std::array<std::uint8_t, 3>& rgb) {
  // One added to each channel, so that a black point has a chromaticity.
  const double r = rgb[0] + 1.0, g = rgb[1] + 1.0, b = rgb[2] + 1.0;
  return Eigen::Vector2d(r, g) / (r + g + b);
}

}  // namespace

FoulingEstimate estimateFouling(const std::vector<FusedPoint>& cloud, const SurfaceFrame& frame,
                                const FoulingEstimateOptions& options) {
  FoulingEstimate estimate;
  std::vector<long> histogram(kBins * kBins, 0);
  for (const FusedPoint& point : cloud) {
    const Eigen::Vector2d c = chromaticity(point.rgb);
    const int i = std::min(kBins - 1, static_cast<int>(c.x() * kBins));
    const int j = std::min(kBins - 1, static_cast<int>(c.y() * kBins));
    ++histogram[i * kBins + j];
  }
  const long mode = std::max_element(histogram.begin(), histogram.end()) - histogram.begin();
  estimate.paint_red = (mode / kBins + 0.5) / kBins;
  estimate.paint_green = (mode % kBins + 0.5) / kBins;
  const Eigen::Vector2d paint(estimate.paint_red, estimate.paint_green);
  for (const FusedPoint& point : cloud) {
    RegionFouling& region = estimate.regions[frame.regionAt(frame.locate(point.position.cast<double>()))];
    ++region.points;
    region.fouled += (chromaticity(point.rgb) - paint).norm() > options.colour_distance;
  }
  return estimate;
}

int levelOfFoulingOfCover(double cover_percent) {
  if (cover_percent > 40) return 5;
  if (cover_percent > 15) return 4;
  if (cover_percent > 5) return 3;
  if (cover_percent >= 1) return 2;
  return 1;
}

}  // namespace hullmap
