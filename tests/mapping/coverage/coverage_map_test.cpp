// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/coverage_map.h"

#include <gtest/gtest.h>

#include "support/painted_plate.h"

namespace hullmap {
namespace {

// A 1 m plate of 2 cm squares: its left half (x < 0) seen well, its right
// half seen, and a 10 cm square hole in the left half that no view sees.
struct SeenPlate {
  TriangleMesh mesh;
  std::vector<FaceCoverage> coverage;
  SurfaceFrame frame;
};

SeenPlate seenPlate() {
  SeenPlate s;
  testing_support::appendPlate(s.mesh, 50, 0.5, 0.6);
  s.coverage.resize(s.mesh.faces.size());
  for (size_t f = 0; f < s.mesh.faces.size(); ++f) {
    const auto& [a, b, c] = s.mesh.faces[f];
    const Eigen::Vector3f centroid = (s.mesh.positions[a] + s.mesh.positions[b] + s.mesh.positions[c]) / 3;
    const bool hole = centroid.x() > -0.3f && centroid.x() < -0.2f && centroid.y() > 0.1f && centroid.y() < 0.2f;
    if (hole) continue;
    s.coverage[f].views = 3;
    s.coverage[f].best_gsd_m = centroid.x() < 0 ? 0.0004f : 0.0008f;
    s.coverage[f].views_well = centroid.x() < 0 ? 2 : 0;
  }
  s.frame = SurfaceFrame::unrolled(s.mesh);
  return s;
}

TEST(CoverageMap, UnrollsTheSurveyedAreaAndFindsTheHoleNoViewSaw) {
  const SeenPlate s = seenPlate();
  const CoverageMap map = unrollCoverage(s.mesh, s.coverage, s.frame.locate(s.mesh), {}, 0.01);
  ASSERT_EQ(map.state.cols, 100);
  ASSERT_EQ(map.state.rows, 100);
  const CoverageGaps unseen = findGaps(map, CellState::kSeen, s.frame);
  ASSERT_EQ(unseen.gaps.size(), 1u);
  const CoverageGap& gap = unseen.gaps[0];
  EXPECT_EQ(gap.number, 1);
  EXPECT_NEAR(gap.area_m2, 0.01, 0.002);
  // At the hole, 0.25 m from one edge and 0.35 m from another: a square
  // plate's principal axes may fall either way round and either way up.
  const double u = std::min(gap.centre.x(), 1 - gap.centre.x()), v = std::min(gap.centre.y(), 1 - gap.centre.y());
  EXPECT_NEAR(std::min(u, v), 0.25, 0.01);
  EXPECT_NEAR(std::max(u, v), 0.35, 0.01);
  EXPECT_NEAR(gap.high.x() - gap.low.x(), 0.1, 0.021);
  EXPECT_LT((gap.inside - gap.centre).norm(), 0.01);  // a square's centre lies in it
  EXPECT_EQ(unseen.label(static_cast<int>((gap.centre.y() - map.low.y()) / map.cell_m),
                         static_cast<int>((gap.centre.x() - map.low.x()) / map.cell_m)),
            1);
  // Not seen well: the right half and the hole, apart, the half first.
  const CoverageGaps not_well = findGaps(map, CellState::kSeenWell, s.frame);
  ASSERT_EQ(not_well.gaps.size(), 2u);
  EXPECT_NEAR(not_well.gaps[0].area_m2, 0.5, 0.02);
  EXPECT_NEAR(not_well.gaps[1].area_m2, 0.01, 0.002);
  // The finest GSD where seen, NaN in the hole.
  EXPECT_TRUE(std::isnan(map.gsd_m(static_cast<int>((gap.centre.y() - map.low.y()) / map.cell_m),
                                   static_cast<int>((gap.centre.x() - map.low.x()) / map.cell_m))));
}

TEST(CoverageMap, IsEmptyWhereNoFaceIsSeen) {
  SeenPlate s = seenPlate();
  for (FaceCoverage& face : s.coverage) face = FaceCoverage{};
  const CoverageMap map = unrollCoverage(s.mesh, s.coverage, s.frame.locate(s.mesh), {});
  EXPECT_TRUE(map.state.empty());
  EXPECT_TRUE(findGaps(map, CellState::kSeen, s.frame).gaps.empty());
}

}  // namespace
}  // namespace hullmap
