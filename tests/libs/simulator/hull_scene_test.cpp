// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/hull_scene.h"

#include <gtest/gtest.h>

#include <optional>
#include <random>
#include <vector>

namespace hullmap {
namespace {

const HullForm kHull{30.0, 6.0, 5.0, 1.5};

HullStructure withSeaChest() {
  HullStructure structure;
  structure.sea_chest = SeaChest{};
  return structure;
}

TEST(SurfaceAtlas, HoldsTheAppearanceAtItsGridPointsAndIsLinearOnItsTriangles) {
  const HullAppearance appearance(3, withSeaChest());
  const SurfaceAtlas atlas(appearance, kHull.length_m, kHull.sectionLength());
  const double d = SurfaceAtlas::kSpacingM;
  std::mt19937_64 random(1);
  std::uniform_int_distribution<std::int64_t> i(20000, 23000), j(5000, 6400);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::int64_t a = i(random), b = j(random);
    const SurfaceDetail detail = appearance.detailAt(a * d, b * d);
    ASSERT_EQ(atlas.gridHeight(a, b), detail.height_m);
    ASSERT_NEAR(atlas.height(a * d, b * d), detail.height_m, 1e-9);
    ASSERT_NEAR((atlas.sample(a * d, b * d, true).albedo - detail.albedo).norm(), 0, 1e-4);
    // Inside the cell's lower triangle, the plane through its three corners.
    const double h00 = atlas.gridHeight(a, b), h10 = atlas.gridHeight(a + 1, b), h11 = atlas.gridHeight(a + 1, b + 1);
    const double fu = 0.7, fv = 0.2;
    const SurfaceAtlas::HeightSample inside = atlas.sample((a + fu) * d, (b + fv) * d, false).relief;
    ASSERT_NEAR(inside.height_m, h00 + fu * (h10 - h00) + fv * (h11 - h10), 1e-9);
    ASSERT_NEAR(inside.slope_x, (h10 - h00) / d, 1e-6);
    // A block's highest relief bounds every height in it.
    for (double above : {-1.0, 0.0, 0.001, 0.01}) {
      const SurfaceAtlas::Block block = atlas.blockBelow((a + fu) * d, (b + fv) * d, above);
      ASSERT_GE(block.highest_m, inside.height_m);
      ASSERT_LE(block.highest_m, appearance.highestRelief());
      ASSERT_GE((a + fu) * d, block.x0);
      ASSERT_LT((a + fu) * d, block.x1);
      if (block.highest_m >= above) {
        ASSERT_NEAR(block.x1 - block.x0, 4 * d, 1e-12);
      }
    }
  }
}

TEST(SurfaceAtlas, ReleasesTilesNoRayNeededForTwoFrames) {
  const HullAppearance appearance(3, HullStructure{});
  SurfaceAtlas atlas(appearance, kHull.length_m, kHull.sectionLength());
  atlas.beginFrame();
  atlas.height(10, 2);
  const std::size_t one_tile = atlas.residentBytes();
  EXPECT_GT(one_tile, 0u);
  atlas.height(11, 2);
  EXPECT_EQ(atlas.residentBytes(), 2 * one_tile);
  atlas.beginFrame();
  atlas.height(11, 2);
  atlas.beginFrame();  // the tile at x = 10 m went unused for a frame: kept
  EXPECT_EQ(atlas.residentBytes(), 2 * one_tile);
  atlas.beginFrame();  // and now for two
  EXPECT_EQ(atlas.residentBytes(), one_tile);
}

TEST(SurfaceAtlas, PreparesEachTileOnceAndOnlyForCoveredPoints) {
  const HullAppearance appearance(3, HullStructure{});
  const SurfaceAtlas atlas(appearance, kHull.length_m, kHull.sectionLength());
  // Two points in one tile (a tile is 0.128 m square), one in the next, two off the hull.
  atlas.prepareTilesAt({{10.01, 2.01}, {10.02, 2.02}, {10.2, 2.01}, {-1, 2}, {10, -1}});
  const std::size_t prepared = atlas.residentBytes();
  atlas.height(10.2, 2.01);
  atlas.height(10.01, 2.02);
  EXPECT_EQ(atlas.residentBytes(), prepared);  // nothing left to build
  atlas.height(11, 2);
  EXPECT_EQ(atlas.residentBytes(), 3 * prepared / 2);
}

TEST(HullScene, PreparesTheTilesItsRaysReadOnTheSideAndTheBottom) {
  const HullAppearance appearance(3, withSeaChest());
  const HullScene scene(kHull, appearance);
  std::vector<Scene::ProbeRay> probes;
  for (double s0 : {2.2, 6.5}) {  // side, bottom
    const Eigen::Vector3d normal = kHull.normalAt(s0);
    const Eigen::Vector3d direction = (-normal + 0.3 * Eigen::Vector3d::UnitX()).normalized();
    probes.push_back({kHull.pointAt(12.0, s0) - 0.8 * direction, direction});
  }
  scene.prepareFor(probes);
  const std::size_t prepared = scene.atlas().residentBytes();
  EXPECT_GT(prepared, 0u);
  for (const Scene::ProbeRay& probe : probes) ASSERT_TRUE(scene.intersect(probe.origin, probe.direction));
  EXPECT_EQ(scene.atlas().residentBytes(), prepared);
}

// The first crossing of the relief along a ray, by brute force: dense
// sampling of the ray, then bisection.
std::optional<double> firstCrossing(const HullForm& hull, const SurfaceAtlas& atlas, const Eigen::Vector3d& origin,
                                    const Eigen::Vector3d& direction, double from, double to) {
  auto above = [&](double t) {
    const SurfaceLocation location = locateOnHull(hull, origin + t * direction);
    return location.height - atlas.height(location.x, location.s);
  };
  constexpr double kStep = 2e-6;
  for (double t = from; t < to; t += kStep) {
    if (above(t + kStep) > 0) continue;
    double low = t, high = t + kStep;
    for (int k = 0; k < 40; ++k) (above(0.5 * (low + high)) > 0 ? low : high) = 0.5 * (low + high);
    return 0.5 * (low + high);
  }
  return std::nullopt;
}

TEST(HullScene, FindsTheFirstCrossingOfTheReliefAsBruteForceDoes) {
  const HullAppearance appearance(3, withSeaChest());
  const HullScene scene(kHull, appearance);
  std::mt19937_64 random(2);
  // Rays at up to 60 degrees from the normal onto the side, the bilge and the sea chest.
  std::uniform_real_distribution<double> x(10.9, 11.5), s(2.75, 4.2), tilt(-1.0, 1.0);
  int relief_hits = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double x0 = x(random), s0 = s(random);
    const Eigen::Vector3d normal = kHull.normalAt(s0), tangent = kHull.sectionTangentAt(s0);
    const Eigen::Vector3d direction =
        (-normal + tilt(random) * Eigen::Vector3d::UnitX() + tilt(random) * tangent).normalized();
    const Eigen::Vector3d origin = kHull.pointAt(x0, s0) - 0.5 * direction;
    const std::optional<SurfaceSample> hit = scene.intersect(origin, direction);
    ASSERT_TRUE(hit);
    const std::optional<double> expected = firstCrossing(kHull, scene.atlas(), origin, direction, 0.4, 0.6);
    ASSERT_TRUE(expected);
    ASSERT_NEAR(hit->distance, *expected, 1e-7) << "x " << x0 << " s " << s0;
    const SurfaceLocation location = locateOnHull(kHull, hit->point);
    relief_hits += std::abs(location.height) > 1e-4;
    ASSERT_LT(hit->normal.dot(direction), 0);
    ASSERT_NEAR(hit->normal.norm(), 1, 1e-12);
  }
  EXPECT_GT(relief_hits, 30);  // the rays met fouling, welds and the recess, not only paint
}

TEST(HullScene, MeetsThePaintsRunsSagsAndBlistersWhereBruteForceDoes) {
  // The paint's relief is part of the traced surface, so that the depth
  // ground truth holds it exactly: rays aimed at thickened paint (runs and
  // sags on a fresh hull, blisters too in service) meet the relief where a
  // dense search along them does.
  for (HullCondition condition : {HullCondition::kFreshlyPainted, HullCondition::kInService}) {
    const HullStructure plating;
    const HullAppearance appearance(3, plating, condition);
    const HullScene scene(kHull, appearance);
    std::vector<Eigen::Vector2d> targets;
    for (double x = 10; x < 12 && targets.size() < 40; x += 0.0013) {
      for (double s = 1; s < 3 && targets.size() < 40; s += 0.0017) {
        const double paint = appearance.detailAt(x, s).height_m - plating.steelHeight(x, s);
        if (paint > 5e-5 && paint < PaintFilm::kThickestExcessM + PaintDamage::kHighestBlisterM) targets.push_back({x, s});
      }
    }
    ASSERT_EQ(targets.size(), 40u);
    std::mt19937_64 random(6);
    std::uniform_real_distribution<double> tilt(-0.5, 0.5);
    for (const Eigen::Vector2d& target : targets) {
      const Eigen::Vector3d normal = kHull.normalAt(target.y()), tangent = kHull.sectionTangentAt(target.y());
      const Eigen::Vector3d direction =
          (-normal + tilt(random) * Eigen::Vector3d::UnitX() + tilt(random) * tangent).normalized();
      const Eigen::Vector3d origin = kHull.pointAt(target.x(), target.y()) - 0.5 * direction;
      const std::optional<SurfaceSample> hit = scene.intersect(origin, direction);
      const std::optional<double> expected = firstCrossing(kHull, scene.atlas(), origin, direction, 0.49, 0.51);
      ASSERT_TRUE(hit && expected);
      ASSERT_NEAR(hit->distance, *expected, 1e-7) << target.transpose();
      EXPECT_GT(locateOnHull(kHull, hit->point).height, 1e-5);  // on the paint's relief, not under it
    }
  }
}

TEST(HullScene, FollowsRaysThatCrossFromAFlatPartOntoTheBilgeInsideTheRelief) {
  const HullAppearance appearance(3, HullStructure{});
  const HullScene scene(kHull, appearance);
  std::mt19937_64 random(4);
  // Grazing rays along the section, aimed within millimetres of where the
  // side and the bottom meet the bilge, from either side of each seam.
  const double side_end = kHull.sideLength(), bottom_start = kHull.sideLength() + kHull.bilgeLength();
  std::uniform_real_distribution<double> x(10.0, 12.0), offset(-0.004, 0.004), along(-0.2, 0.2);
  for (int trial = 0; trial < 200; ++trial) {
    const double s0 = (trial % 2 ? side_end : bottom_start) + offset(random);
    const Eigen::Vector3d normal = kHull.normalAt(s0), tangent = kHull.sectionTangentAt(s0);
    const double sign = trial % 4 < 2 ? 1 : -1;  // down or up the section
    const Eigen::Vector3d direction =
        (-0.15 * normal + sign * tangent + along(random) * Eigen::Vector3d::UnitX()).normalized();
    const Eigen::Vector3d origin = kHull.pointAt(x(random), s0) - 0.1 * direction;
    const std::optional<SurfaceSample> hit = scene.intersect(origin, direction);
    const std::optional<double> expected = firstCrossing(kHull, scene.atlas(), origin, direction, 0.0, 0.3);
    ASSERT_EQ(hit.has_value(), expected.has_value()) << "trial " << trial;
    // Within a micrometre: the bilge's march meets its tolerance in height,
    // which these grazing rays stretch along their length.
    if (hit) {
      ASSERT_NEAR(hit->distance, *expected, 1e-6) << "trial " << trial;
    }
  }
}

TEST(HullScene, HitsTheReliefHeadOnAlongTheNormal) {
  const HullAppearance appearance(3, withSeaChest());
  const HullScene scene(kHull, appearance);
  for (double s0 : {2.2, 2.9, 4.3, 6.5}) {  // side, sea chest, bilge, bottom
    const Eigen::Vector3d normal = kHull.normalAt(s0), tangent = kHull.sectionTangentAt(s0);
    for (double tilt : {0.0, 1e-9, 1e-4}) {
      const Eigen::Vector3d direction = (-normal + tilt * (Eigen::Vector3d::UnitX() + tangent)).normalized();
      const Eigen::Vector3d origin = kHull.pointAt(11.0, s0) - 0.6 * direction;
      const std::optional<SurfaceSample> hit = scene.intersect(origin, direction);
      ASSERT_TRUE(hit) << "s " << s0 << " tilt " << tilt;
      const SurfaceLocation location = locateOnHull(kHull, hit->point);
      EXPECT_NEAR(location.height, scene.atlas().height(location.x, location.s), 1e-8) << "s " << s0;
    }
  }
}

TEST(HullScene, TracesRaysSideBySideAsItTracesEachAlone) {
  HullStructure structure = withSeaChest();
  structure.bilge_keel = BilgeKeel{};
  const HullAppearance appearance(3, structure);
  const HullScene scene(kHull, appearance);
  std::mt19937_64 random(5);
  // Cameras off the side, the sea chest, the seam of the side and the bilge
  // (rays running from one onto the other), the bilge keel, the bottom and
  // the hull's end (rays that pass it), each with its cone of rays.
  struct Placement {
    double x, s, standoff, tilt;
  };
  const double seam = kHull.sideLength(), keel = seam + 0.5 * kHull.bilgeLength();
  const std::vector<Placement> placements = {{11.0, 2.2, 0.3, 0.6},  {11.0, 2.9, 0.3, 0.6},  {11.0, seam, 0.05, 2.5},
                                             {11.0, keel + 0.15, 0.4, 0.6}, {11.0, 6.5, 0.3, 0.6}, {0.05, 2.2, 0.1, 1.5}};
  std::uniform_real_distribution<double> spread(-1.0, 1.0);
  std::bernoulli_distribution in_packet(0.8);
  // One fixed set of rays, whatever the lane count (2, 4 or 8 with the
  // target's vector unit): 2400 cameras with 8 rays each, taken a packet of
  // kLanes at a time, so that the counts below are the same on every CPU.
  constexpr int kCameras = 2400, kRaysPerCamera = 8, kRays = kCameras * kRaysPerCamera;
  static_assert(kRays % kLanes == 0, "whole packets");
  struct TestRay {
    Eigen::Vector3d origin, direction;
    bool active;
  };
  std::vector<TestRay> rays;
  rays.reserve(kRays);
  for (int trial = 0; trial < kCameras; ++trial) {
    const Placement& placement = placements[trial % placements.size()];
    const double x0 = placement.x + 0.01 * spread(random), s0 = placement.s + 0.01 * spread(random);
    const Eigen::Vector3d normal = kHull.normalAt(s0), tangent = kHull.sectionTangentAt(s0);
    const Eigen::Vector3d camera = kHull.pointAt(x0, s0) + placement.standoff * normal;
    auto tilt = [&] { return placement.tilt * spread(random); };
    for (int k = 0; k < kRaysPerCamera; ++k) {
      const double along = tilt(), across = tilt();
      const Eigen::Vector3d direction = (-normal + along * Eigen::Vector3d::UnitX() + across * tangent).normalized();
      rays.push_back({camera, direction, in_packet(random)});
    }
  }
  int hits = 0, misses = 0;
  for (int first = 0; first < kRays; first += kLanes) {
    LaneVector3 origin{}, direction{};
    LaneMask active{};
    for (int lane = 0; lane < kLanes; ++lane) {
      const TestRay& ray = rays[first + lane];
      active[lane] = ray.active ? -1 : 0;
      origin.x[lane] = ray.origin.x();
      origin.y[lane] = ray.origin.y();
      origin.z[lane] = ray.origin.z();
      direction.x[lane] = ray.direction.x();
      direction.y[lane] = ray.direction.y();
      direction.z[lane] = ray.direction.z();
    }
    const Scene::LaneHits together = scene.intersectLanes(origin, direction, active);
    for (int lane = 0; lane < kLanes; ++lane) {
      const TestRay& ray = rays[first + lane];
      if (!active[lane]) {
        ASSERT_EQ(together.hit[lane], 0);
        continue;
      }
      const std::optional<SurfaceSample> alone = scene.intersect(ray.origin, ray.direction);
      ASSERT_EQ(together.hit[lane] != 0, alone.has_value()) << "ray " << first + lane;
      if (!alone) {
        ++misses;
        continue;
      }
      ++hits;
      ASSERT_NEAR(together.distance[lane], alone->distance, 1e-12) << "ray " << first + lane;
      const Eigen::Vector3d point(together.point.x[lane], together.point.y[lane], together.point.z[lane]);
      const Eigen::Vector3d normal_together(together.normal.x[lane], together.normal.y[lane], together.normal.z[lane]);
      ASSERT_NEAR((point - alone->point).norm(), 0, 1e-12);
      ASSERT_NEAR((normal_together - alone->normal).norm(), 0, 1e-12);
      for (int c = 0; c < 3; ++c) ASSERT_EQ(together.albedo[c][lane], alone->albedo[c]);
    }
  }
  // Both outcomes common among the active rays (about 0.8 of 19200).
  EXPECT_GT(hits, kRays / 2);
  EXPECT_GT(misses, kRays / 50);
}

TEST(HullScene, MissesWhatLiesOffTheHull) {
  const HullAppearance appearance(3, HullStructure{});
  const HullScene scene(kHull, appearance);
  EXPECT_FALSE(scene.intersect({10, 7, -2}, {0, 1, 0}));   // looking away
  EXPECT_FALSE(scene.intersect({-1, 7, -2}, Eigen::Vector3d(-1, -1, 0).normalized()));  // past the stern
}

TEST(Fouling, NicheAreasFoulMoreThanTheOpenHull) {
  const HullAppearance appearance(3, withSeaChest());
  const double chest = appearance.macrofoulingCover(kSeaChestRegion);
  const double open_hull = appearance.macrofoulingCover(appearance.regionAt(11.2, 2.2));
  EXPECT_GT(chest, open_hull);
  EXPECT_EQ(appearance.regionAt(11.0, 3.0), kSeaChestRegion);
  EXPECT_EQ(appearance.regionName(appearance.regionAt(11.2, 2.2)), "x 11-12 m, s 2-3 m");
  const int level = appearance.levelOfFouling(kSeaChestRegion);
  EXPECT_GE(level, appearance.levelOfFouling(appearance.regionAt(11.2, 2.2)));
  EXPECT_LE(level, 5);
}

}  // namespace
}  // namespace hullmap
