// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/fouling_estimate.h"

#include <algorithm>
#include <cmath>

namespace hullmap {
namespace {

constexpr int kBins = 100;  // chromaticity bins of 0.01

// One added to each channel, so that a black point has a chromaticity.
double brightness(const std::array<std::uint8_t, 3>& rgb) { return rgb[0] + rgb[1] + rgb[2] + 3.0; }

Eigen::Vector2d chromaticity(const std::array<std::uint8_t, 3>& rgb) {
  return Eigen::Vector2d(rgb[0] + 1.0, rgb[1] + 1.0) / brightness(rgb);
}

// The median brightness of the points whose chromaticity lies within
// `radius` of the paint's, from a histogram of the 766 possible sums.
double paintBrightness(const std::vector<FusedPoint>& cloud, const Eigen::Vector2d& paint, double radius) {
  std::vector<long> histogram(3 * 255 + 4, 0);
  long count = 0;
  for (const FusedPoint& point : cloud) {
    if ((chromaticity(point.rgb) - paint).norm() > radius) continue;
    ++histogram[static_cast<size_t>(brightness(point.rgb))];
    ++count;
  }
  long below = 0;
  for (size_t sum = 0; sum < histogram.size(); ++sum) {
    below += histogram[sum];
    if (2 * below >= count) return static_cast<double>(sum);
  }
  return 0;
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
  // The paint's own points: half the distance at which a point stops
  // being paint, so that its slime-tinted fringe does not darken it.
  estimate.paint_brightness = paintBrightness(cloud, paint, 0.5 * options.colour_distance);
  const double bright = options.brighter_than_paint * estimate.paint_brightness;
  for (const FusedPoint& point : cloud) {
    RegionFouling& region = estimate.regions[frame.regionAt(frame.locate(point.position.cast<double>()))];
    ++region.points;
    const double distance = (chromaticity(point.rgb) - paint).norm();
    region.fouled += distance > options.organism_tint ||
                     (distance > options.colour_distance && brightness(point.rgb) > bright);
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
