// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/surface_frame.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <numeric>

#include "support/painted_plate.h"

namespace hullmap {
namespace {

HullDescription hullWithSeaChest() {
  HullDescription hull;
  hull.niche_areas.push_back({"sea chest", 10.9, 11.5, 2.75, 3.15});
  return hull;
}

TEST(SurfaceFrame, PlacesPointsOnTheHullAlongTheShipAndDownTheSectionInTheSimulatorsRegions) {
  const HullDescription hull = hullWithSeaChest();
  const SurfaceFrame frame = SurfaceFrame::ofHull(hull);
  ASSERT_TRUE(frame.hullKnown());
  // On the side, round the bilge and on the bottom, 3 mm out in the water.
  for (const Eigen::Vector2d& xs : {Eigen::Vector2d(9.5, 2.5), Eigen::Vector2d(4.2, 4.1), Eigen::Vector2d(20.7, 7.3)}) {
    const Eigen::Vector3d point = hull.form.pointAt(xs.x(), xs.y()) + 0.003 * hull.form.normalAt(xs.y());
    EXPECT_TRUE(frame.locate(point).isApprox(xs, 1e-9)) << frame.locate(point).transpose();
  }
  EXPECT_EQ(frame.regionAt({9.5, 2.5}), 903);
  EXPECT_EQ(frame.regionName(903), "x 9-10 m, s 2-3 m");
  EXPECT_EQ(frame.regionPart(903), "side");
  EXPECT_EQ(frame.regionPart(frame.regionAt({4.2, 4.1})), "bilge");
  EXPECT_EQ(frame.regionPart(frame.regionAt({20.7, 7.3})), "bottom");
  // The sea chest, region 0 as in the simulator's regions.json.
  EXPECT_EQ(frame.regionAt({11.0, 3.0}), 0);
  EXPECT_TRUE(frame.isNicheArea(0));
  EXPECT_EQ(frame.regionName(0), "sea chest");
  EXPECT_EQ(frame.regionPart(0), "niche area");
  EXPECT_FALSE(frame.isNicheArea(903));
}

TEST(SurfaceFrame, KnowsEachRegionsWholeAreaOnAKnownHullOnly) {
  const HullDescription hull = hullWithSeaChest();
  const SurfaceFrame frame = SurfaceFrame::ofHull(hull);
  EXPECT_NEAR(*frame.regionArea(903), 1.0, 1e-12);
  // The sea chest's 0.6 x 0.4 m, cut out of the squares it lies in.
  EXPECT_NEAR(*frame.regionArea(0), 0.24, 1e-12);
  EXPECT_NEAR(*frame.regionArea(frame.regionAt({10.5, 2.5})), 1 - 0.1 * 0.25, 1e-12);
  EXPECT_NEAR(*frame.regionArea(frame.regionAt({11.2, 3.5})), 1 - 0.5 * 0.15, 1e-12);
  // The last square down the section ends at the keel's centre line.
  const double section = hull.form.sectionLength();
  const int last = frame.regionAt({9.5, section - 0.01});
  EXPECT_NEAR(*frame.regionArea(last), section - std::floor(section), 1e-12);
  TriangleMesh plate;
  plate.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  plate.faces = {{0, 1, 2}};
  EXPECT_FALSE(SurfaceFrame::unrolled(plate).regionArea(1).has_value());
}

TEST(SurfaceFrame, UnrollsAMeshAlongItsLongestAxisFromItsLowestCornerAndKeepsItsArea) {
  // A 3 m x 1 m plate, turned out of every axis.
  TriangleMesh mesh;
  testing_support::appendPlate(mesh, 30, 0.5, 0.0);
  const Eigen::Matrix3f turn =
      (Eigen::AngleAxisf(0.4f, Eigen::Vector3f::UnitX()) * Eigen::AngleAxisf(1.1f, Eigen::Vector3f::UnitZ())).matrix();
  for (Eigen::Vector3f& p : mesh.positions) p = turn * Eigen::Vector3f(3 * p.x(), p.y(), 0) + Eigen::Vector3f(1, 2, 3);
  const SurfaceFrame frame = SurfaceFrame::unrolled(mesh);
  EXPECT_FALSE(frame.hullKnown());
  const std::vector<Eigen::Vector2d> surface = frame.locate(mesh);
  Eigen::Vector2d low(INFINITY, INFINITY), high(-INFINITY, -INFINITY);
  for (const Eigen::Vector2d& uv : surface) {
    low = low.cwiseMin(uv);
    high = high.cwiseMax(uv);
  }
  EXPECT_NEAR(low.x(), 0, 1e-5);
  EXPECT_NEAR(low.y(), 0, 1e-5);
  EXPECT_NEAR(high.x(), 3, 1e-5);
  EXPECT_NEAR(high.y(), 1, 1e-5);
  EXPECT_EQ(frame.regionName(frame.regionAt({2.5, 0.5})), "u 2-3 m, v 0-1 m");
  std::vector<double> areas = unrolledFaceAreas(mesh, surface);
  EXPECT_NEAR(std::accumulate(areas.begin(), areas.end(), 0.0), 3.0, 1e-4);
  // Wound the other way, the areas stay positive.
  for (auto& face : mesh.faces) std::swap(face[1], face[2]);
  areas = unrolledFaceAreas(mesh, surface);
  EXPECT_NEAR(std::accumulate(areas.begin(), areas.end(), 0.0), 3.0, 1e-4);
  EXPECT_GT(*std::min_element(areas.begin(), areas.end()), 0);
}

}  // namespace
}  // namespace hullmap
