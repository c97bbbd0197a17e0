// SPDX-License-Identifier: GPL-3.0-or-later
// Frames grouped by their water, so that what is built from the model once
// (a matcher, a table of rays) is built again only where the water changes.
#include "camera/media_groups.h"

#include <gtest/gtest.h>

namespace hullmap {
namespace {

Media waterOf(double index) {
  RefractiveIndices indices;
  indices.water = index;
  return Media::uniform(indices);
}

TEST(GroupByWater, ANewMatcherOnlyWhereTheIndicesMoveBeyondTheTolerance) {
  // A slow drift of 4e-6 a frame: runs of three within 1e-5 of their first.
  std::vector<Media> media;
  for (int i = 0; i < 7; ++i) media.push_back(waterOf(1.34 + 4e-6 * i));
  const std::vector<std::vector<size_t>> groups = groupByWater(media, 1e-5);
  ASSERT_EQ(groups.size(), 3u);
  EXPECT_EQ(groups[0], (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(groups[1], (std::vector<size_t>{3, 4, 5}));
  EXPECT_EQ(groups[2], (std::vector<size_t>{6}));
  // The same water throughout: one matcher.
  EXPECT_EQ(groupByWater(std::vector<Media>(5, waterOf(1.34)), 1e-5).size(), 1u);
  EXPECT_NEAR(largestIndexDifference(waterOf(1.34), waterOf(1.3401)), 1e-4, 1e-12);
}

}  // namespace
}  // namespace hullmap
