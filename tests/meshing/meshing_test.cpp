// SPDX-License-Identifier: GPL-3.0-or-later
// Meshing: thinning averages the points of each cube, advancing front on a
// sampled plate keeps what was not seen open, the cleanup fills small
// holes, removes crumbs and decimates flat plates.
#include <gtest/gtest.h>
#include <omp.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <random>
#include <thread>

#include "cleanup/mesh_cleanup.h"
#include "reconstruction/advancing_front.h"
#include "reconstruction/point_smoothing.h"
#include "reconstruction/point_thinning.h"

namespace hullmap {
namespace {

// A 10 cm plate z = 0 sampled every millimetre (jittered by 0.1 mm in the
// plane, as fused points are never on a grid), without a disc of
// `hole_radius_m` round its centre.
std::vector<Eigen::Vector3f> plate(double hole_radius_m) {
  std::mt19937 random(5);
  std::uniform_real_distribution<float> jitter(-0.0001f, 0.0001f);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i <= 100; ++i) {
    for (int j = 0; j <= 100; ++j) {
      const Eigen::Vector3f p(0.001f * i + jitter(random), 0.001f * j + jitter(random), 0);
      if ((p - Eigen::Vector3f(0.05f, 0.05f, 0)).norm() >= hole_radius_m) points.push_back(p);
    }
  }
  return points;
}

double areaOf(const std::vector<Eigen::Vector3f>& positions, const std::vector<std::array<std::uint32_t, 3>>& faces) {
  double area = 0;
  for (const auto& f : faces) {
    area += 0.5 * (positions[f[1]] - positions[f[0]]).cross(positions[f[2]] - positions[f[0]]).cast<double>().norm();
  }
  return area;
}

TEST(PointThinning, AveragesThePointsOfEachCubeByConfidence) {
  std::vector<FusedPoint> points(3);
  points[0].position = Eigen::Vector3f(0.0005f, 0.0005f, 0.0005f);
  points[1].position = Eigen::Vector3f(0.0025f, 0.0005f, 0.0005f);  // the same 3 mm cube
  points[2].position = Eigen::Vector3f(0.0045f, 0.0005f, 0.0005f);  // the next
  points[0].confidence = 1, points[1].confidence = 0.5f, points[2].confidence = 0.8f;
  points[0].normal = Eigen::Vector3f(0, 0, 1), points[1].normal = Eigen::Vector3f(0, 1, 0);
  points[2].normal = Eigen::Vector3f(1, 0, 0);
  points[0].rgb = {200, 0, 0}, points[1].rgb = {50, 30, 0};
  points[0].views = 2, points[1].views = 5, points[2].views = 3;
  const std::vector<FusedPoint> thinned = thinToSpacing(points, 0.003);
  ASSERT_EQ(thinned.size(), 2u);
  EXPECT_NEAR(thinned[0].position.x(), (0.0005 + 0.5 * 0.0025) / 1.5, 1e-7);
  EXPECT_NEAR(thinned[0].normal.norm(), 1, 1e-6);
  EXPECT_NEAR(thinned[0].normal.z() / thinned[0].normal.y(), 2, 1e-5);
  EXPECT_EQ(thinned[0].rgb[0], 150);  // (200 + 0.5 * 50) / 1.5
  EXPECT_EQ(thinned[0].rgb[1], 10);
  EXPECT_NEAR(thinned[0].confidence, (1 + 0.25) / 1.5, 1e-6);
  EXPECT_EQ(thinned[0].views, 5);
  EXPECT_EQ(thinned[1].position, points[2].position);
  EXPECT_EQ(thinToSpacing(points, 0).size(), 3u);
}

// A gently curved sheet (z = x^2, a quadric the jet holds exactly) with
// 1 mm of noise: the points asked for move onto it, the others stay.
TEST(PointSmoothing, MovesThePointsOntoTheFittedQuadric) {
  std::mt19937 random(4);
  std::uniform_real_distribution<float> along(-0.05f, 0.05f);
  std::normal_distribution<float> noise(0, 0.001f);
  std::vector<Eigen::Vector3f> noisy;
  for (int i = 0; i < 4000; ++i) {
    const float x = along(random), y = along(random);
    noisy.emplace_back(x, y, x * x + noise(random));
  }
  const std::vector<Eigen::Vector3f> smoothed = jetSmoothed(noisy, 128, 0);
  ASSERT_EQ(smoothed.size(), noisy.size());
  double noisy_squares = 0, smoothed_squares = 0, moved_along_the_sheet = 0;
  for (size_t i = 0; i < noisy.size(); ++i) {
    const auto off = [](const Eigen::Vector3f& p) { return p.z() - p.x() * p.x(); };
    noisy_squares += off(noisy[i]) * off(noisy[i]);
    smoothed_squares += off(smoothed[i]) * off(smoothed[i]);
    moved_along_the_sheet = std::max(moved_along_the_sheet, static_cast<double>((smoothed[i] - noisy[i]).head<2>().norm()));
  }
  // 128 neighbours average the noise down about fourfold (more at the
  // centre, less at the sheet's edges), each point moving along the
  // quadric's normal, nearly across the sheet.
  EXPECT_LT(std::sqrt(smoothed_squares / noisy.size()), 0.3 * std::sqrt(noisy_squares / noisy.size()));
  EXPECT_LT(moved_along_the_sheet, 0.0005);
  // Each point from the points as they were: the same on any number of threads.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const std::vector<Eigen::Vector3f> on_one_thread = jetSmoothed(noisy, 128, 0);
  omp_set_num_threads(std::max(2, threads));
  const std::vector<Eigen::Vector3f> on_several = jetSmoothed(noisy, 128, 0);
  omp_set_num_threads(threads);
  EXPECT_EQ(on_one_thread, on_several);
  // Too few points for a quadric, or none asked for: as they were.
  EXPECT_EQ(jetSmoothed(noisy, 0, 0), noisy);
  const std::vector<Eigen::Vector3f> five(noisy.begin(), noisy.begin() + 5);
  EXPECT_EQ(jetSmoothed(five, 128, 0), five);
}

// A plate with a bar 6 mm wide and 3 mm high across it (a grating's bar),
// in points 1 mm apart with 0.2 mm of noise: over 512 neighbours (about
// 2.5 cm) the quadric flattens the bar; with the neighbourhood halved
// where the fit leaves its points more than 0.5 mm off, the bar keeps its
// height, and the plate away from it is smoothed as much as before.
TEST(PointSmoothing, HalvesTheNeighbourhoodWhereTheQuadricDoesNotFit) {
  std::mt19937 random(7);
  std::normal_distribution<float> noise(0, 0.0002f);
  auto height = [](float x) { return std::abs(x) < 0.003f ? 0.003f : 0.0f; };
  std::vector<Eigen::Vector3f> noisy;
  for (int i = -40; i <= 40; ++i) {
    for (int j = -40; j <= 40; ++j) {
      const float x = 0.001f * static_cast<float>(i), y = 0.001f * static_cast<float>(j);
      noisy.emplace_back(x, y, height(x) + noise(random));
    }
  }
  const std::vector<Eigen::Vector3f> fixed_scale = jetSmoothed(noisy, 512, 0);
  const std::vector<Eigen::Vector3f> chosen_scale = jetSmoothed(noisy, 512, 0.0005);
  auto rmsOff = [&](const std::vector<Eigen::Vector3f>& points, bool on_bar) {
    double squares = 0;
    int count = 0;
    for (const Eigen::Vector3f& p : points) {
      if (std::abs(p.y()) > 0.02f) continue;  // away from the sheet's ends
      if (on_bar ? std::abs(p.x()) > 0.0015f : std::abs(p.x()) < 0.02f || std::abs(p.x()) > 0.03f) continue;
      squares += (p.z() - height(p.x())) * (p.z() - height(p.x()));
      ++count;
    }
    return std::sqrt(squares / count);
  };
  EXPECT_GT(rmsOff(fixed_scale, true), 0.001);    // the bar flattened by more than a third
  EXPECT_LT(rmsOff(chosen_scale, true), 0.0005);  // the bar kept
  EXPECT_LT(rmsOff(chosen_scale, false), 0.5 * 0.0002);  // the plate still smoothed
  EXPECT_NEAR(rmsOff(chosen_scale, false), rmsOff(fixed_scale, false), 0.00003);
}

TEST(AdvancingFront, CoversAPlateAndLeavesWhatWasNotSeenOpen) {
  const std::vector<Eigen::Vector3f> points = plate(0.015);
  const auto faces = advancingFrontSurface(points, AdvancingFrontOptions{});
  const double hole = M_PI * 0.015 * 0.015;
  // The plate less the hole, within a few per cent (the jittered border).
  EXPECT_NEAR(areaOf(points, faces), 0.01 - hole, 0.03 * 0.01);
  for (const auto& f : faces) {
    for (std::uint32_t v : f) ASSERT_LT(v, points.size());
  }
}

// Points on an exact grid, half of them lifted a little: many candidate
// triangles tie, and CGAL orders tied candidates by pointer. The surface
// is the same whatever the thread allocated before (core/reproducible_heap.h).
TEST(AdvancingFront, GivesTheSameSurfaceWhateverItsThreadDidBefore) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i <= 60; ++i) {
    for (int j = 0; j <= 60; ++j) points.emplace_back(0.001f * i, 0.001f * j, (i + j) % 2 ? 0.0002f : 0.0f);
  }
  const auto first = advancingFrontSurface(points, AdvancingFrontOptions{});
  std::vector<std::array<std::uint32_t, 3>> after_other_work;
  std::thread thread([&] {
    std::vector<std::unique_ptr<std::vector<float>>> clutter;
    for (int i = 0; i < 20000; ++i) {
      clutter.push_back(std::make_unique<std::vector<float>>(1 + i % 97));
      if (i % 3 == 0) clutter[i / 3].reset();
    }
    after_other_work = advancingFrontSurface(points, AdvancingFrontOptions{});
  });
  thread.join();
  EXPECT_GT(first.size(), 6000u);
  EXPECT_EQ(after_other_work, first);
}

TEST(MeshCleanup, FillsSmallHolesKeepsLargeOnesAndDecimatesAFlatPlate) {
  const std::vector<Eigen::Vector3f> points = plate(0.004);
  const auto faces = advancingFrontSurface(points, AdvancingFrontOptions{});
  const double before = areaOf(points, faces);
  MeshCleanupOptions options;
  options.max_error_m = 0;  // first without decimation
  MeshCleanupCounts counts;
  const CleanMesh filled = cleanMesh(points, faces, options, counts);
  EXPECT_EQ(counts.faces_not_manifold, 0);
  EXPECT_GE(counts.holes_filled, 1);  // the 8 mm hole
  EXPECT_NEAR(areaOf(filled.positions, filled.faces), 0.01, 0.01 * 0.01);
  EXPECT_GT(areaOf(filled.positions, filled.faces), before);
  // A hole larger than fill_holes_m stays.
  options.fill_holes_m = 0.005;
  MeshCleanupCounts kept_counts;
  cleanMesh(points, faces, options, kept_counts);
  EXPECT_EQ(kept_counts.holes_filled, 0);
  // Decimation: a flat plate needs few triangles inside its (kept) boundary.
  options = MeshCleanupOptions{};
  MeshCleanupCounts decimated_counts;
  const CleanMesh decimated = cleanMesh(points, faces, options, decimated_counts);
  EXPECT_LT(decimated.faces.size(), faces.size() / 20);
  EXPECT_NEAR(areaOf(decimated.positions, decimated.faces), 0.01, 0.01 * 0.01);
  for (const Eigen::Vector3f& p : decimated.positions) ASSERT_NEAR(p.z(), 0, 1e-6);
  // A crumb of two triangles far away is removed.
  std::vector<Eigen::Vector3f> with_crumb = points;
  const std::uint32_t first = static_cast<std::uint32_t>(with_crumb.size());
  for (const Eigen::Vector3f& p : {Eigen::Vector3f(1, 1, 1), Eigen::Vector3f(1.001f, 1, 1), Eigen::Vector3f(1, 1.001f, 1)}) {
    with_crumb.push_back(p);
  }
  auto faces_with_crumb = faces;
  faces_with_crumb.push_back({first, first + 1, first + 2});
  MeshCleanupCounts crumb_counts;
  cleanMesh(with_crumb, faces_with_crumb, options, crumb_counts);
  EXPECT_EQ(crumb_counts.components_removed, 1);
}

}  // namespace
}  // namespace hullmap
