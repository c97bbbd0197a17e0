// SPDX-License-Identifier: GPL-3.0-or-later
#include "atlas/chart_packing.h"

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"

namespace hullmap {
namespace {

// No two rectangles of one page overlap, and each lies on its page.
void expectApartAndOnTheirPages(const std::vector<cv::Size>& sizes, const Packing& packing, int max_px) {
  for (size_t i = 0; i < sizes.size(); ++i) {
    const Placement& a = packing.placements[i];
    ASSERT_LT(a.page, static_cast<int>(packing.pages.size()));
    EXPECT_GE(a.x, 0);
    EXPECT_GE(a.y, 0);
    EXPECT_LE(a.x + sizes[i].width, packing.pages[a.page].width);
    EXPECT_LE(a.y + sizes[i].height, packing.pages[a.page].height);
    EXPECT_LE(packing.pages[a.page].width, max_px);
    EXPECT_LE(packing.pages[a.page].height, max_px);
    for (size_t j = i + 1; j < sizes.size(); ++j) {
      const Placement& b = packing.placements[j];
      if (a.page != b.page) continue;
      const bool apart = a.x + sizes[i].width <= b.x || b.x + sizes[j].width <= a.x ||
                         a.y + sizes[i].height <= b.y || b.y + sizes[j].height <= a.y;
      EXPECT_TRUE(apart) << "rectangles " << i << " and " << j << " overlap";
    }
  }
}

TEST(ChartPacking, PacksEqualSquaresIntoAFullGrid) {
  const std::vector<cv::Size> sizes(16, cv::Size(25, 25));
  const Packing packing = packRectangles(sizes, 100);
  expectApartAndOnTheirPages(sizes, packing, 100);
  ASSERT_EQ(packing.pages.size(), 1u);
  EXPECT_EQ(packing.pages[0], cv::Size(100, 100));
}

TEST(ChartPacking, FillsTheRoomBesideAShortRectangleThatShelvesWouldWaste) {
  // A tall rectangle, then short ones: shelves would put all the short ones
  // in the tall one's shelf or below it; the skyline stacks them beside it.
  const std::vector<cv::Size> sizes = {{50, 100}, {50, 25}, {50, 25}, {50, 25}, {50, 25}};
  const Packing packing = packRectangles(sizes, 100);
  expectApartAndOnTheirPages(sizes, packing, 100);
  ASSERT_EQ(packing.pages.size(), 1u);
  EXPECT_EQ(packing.pages[0], cv::Size(100, 100));
}

TEST(ChartPacking, UsesAFewPagesForManyChartsAndFillsThemWell) {
  std::mt19937 random(3);
  std::uniform_int_distribution<int> side(8, 120);
  std::vector<cv::Size> sizes;
  long area = 0;
  for (int i = 0; i < 800; ++i) {
    sizes.emplace_back(side(random), side(random));
    area += static_cast<long>(sizes.back().area());
  }
  const Packing packing = packRectangles(sizes, 1024);
  expectApartAndOnTheirPages(sizes, packing, 1024);
  long used = 0;
  for (const cv::Size& page : packing.pages) used += static_cast<long>(page.area());
  const double fill = static_cast<double>(area) / used;
  std::printf("%zu pages, %.1f %% of their used area filled\n", packing.pages.size(), 100 * fill);
  EXPECT_GT(fill, 0.8);
}

TEST(ChartPacking, RefusesARectangleLargerThanAPage) {
  EXPECT_THROW(packRectangles({{10, 10}, {101, 5}}, 100), InputError);
}

}  // namespace
}  // namespace hullmap
