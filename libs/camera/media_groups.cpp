// SPDX-License-Identifier: GPL-3.0-or-later
#include "camera/media_groups.h"

#include <algorithm>
#include <cmath>

namespace hullmap {

double largestIndexDifference(const Media& a, const Media& b) {
  double largest = 0;
  for (Channel channel : kAllChannels) {
    const RefractiveIndices &x = a[channel], &y = b[channel];
    largest = std::max({largest, std::abs(x.air - y.air), std::abs(x.port - y.port), std::abs(x.water - y.water)});
  }
  return largest;
}

std::vector<std::vector<size_t>> groupByWater(const std::vector<Media>& media, double tolerance) {
  // Compared with the run's first frame, not with the previous one, so
  // that a slow drift cannot add up beyond the tolerance within a run.
  std::vector<std::vector<size_t>> groups;
  for (size_t i = 0; i < media.size(); ++i) {
    if (groups.empty() || largestIndexDifference(media[groups.back().front()], media[i]) > tolerance) {
      groups.emplace_back();
    }
    groups.back().push_back(i);
  }
  return groups;
}

}  // namespace hullmap
