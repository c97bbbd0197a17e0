// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "bench_projection.h"
#include "camera_report.h"
#include "chromatic_aberration.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "environment_spec.h"
#include "rig/default_rig.h"
#include "sensitivity.h"

namespace hullmap::cli {
namespace {

constexpr double kDegrees = 180.0 / M_PI;

TEST(CameraReport, DefaultRigHasTheThesisFieldsOfView) {
  const std::vector<CameraReport> reports = buildCameraReports(defaultRig(), Channel::kGreen, 1.0);
  ASSERT_EQ(reports.size(), 2u);
  const CameraReport& left = reports.front();
  // 2 mm lens on a Bumblebee2: about 100 degrees in air, about 70 in water.
  EXPECT_NEAR(left.in_air.horizontal * kDegrees, 100.0, 1.0);
  EXPECT_NEAR(left.in_water.horizontal * kDegrees, 69.5, 1.5);
  EXPECT_LT(left.in_water.vertical, left.in_air.vertical);
  ASSERT_EQ(left.shifts.size(), 4u);
  for (const DistanceShifts& s : left.shifts) {
    // Ignoring the port entirely is off by tens of pixels at the corners;
    // a pinhole fitted in water is far better but exact nowhere but at its distance.
    EXPECT_GT(s.in_air_pinhole.corner, 50.0);
    EXPECT_LT(s.fitted_pinhole.mean, s.in_air_pinhole.mean);
    EXPECT_NEAR(s.in_air_pinhole.centre, 0.0, 0.5);
    EXPECT_GT(s.in_air_pinhole.samples, 10000);
  }
  // The fitted pinhole is best at its own distance (1 m, the third row).
  EXPECT_LT(left.shifts[2].fitted_pinhole.mean, left.shifts[0].fitted_pinhole.mean);
}

TEST(CameraReport, ReplacesNoFileWithoutForce) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("hullmap-report-" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  const std::string json = (folder / "report.json").string();
  std::ofstream(json) << "mine";
  CameraReportOptions options;
  options.json_path = json;
  EXPECT_THROW(runCameraReport(options), InputError);
  EXPECT_EQ(readFile(json), "mine");
  // One existing heat map among the sixteen refuses them all, before any work.
  options.json_path = (folder / "new.json").string();
  options.heat_map_dir = folder.string();
  std::ofstream(folder / "right_pixel_shift_in_air_pinhole_3.00m.png") << "mine";
  EXPECT_THROW(runCameraReport(options), InputError);
  EXPECT_FALSE(std::filesystem::exists(folder / "new.json"));
  EXPECT_FALSE(std::filesystem::exists(folder / "left_pixel_shift_fitted_pinhole_0.30m.png"));
  std::filesystem::remove_all(folder);
}

TEST(Sensitivity, TheRightAssumptionCostsNothing) {
  const StereoRig rig = defaultRig();
  const OpticsVariation same = parseOpticsVariation("", defaultRigOptics(), "--assumed");
  const Sensitivity result = analyseSensitivity(applyVariation(rig, same, "--assumed", nullptr),
                                                applyVariation(rig, same, "--assumed", nullptr), 0.5, Channel::kGreen);
  EXPECT_LT(result.projection_px.max, 1e-9);
  EXPECT_LT(result.triangulation_mm.max, 1e-6);
  EXPECT_GT(result.triangulation_mm.samples, 5000);
}

TEST(Sensitivity, FreshWaterAssumedInTheSeaShiftsTheCorners) {
  const StereoRig rig = defaultRig();
  const OpticsVariation fresh = parseOpticsVariation("salinity_psu=0", defaultRigOptics(), "--assumed");
  const OpticsVariation sea = parseOpticsVariation("salinity_psu=35", defaultRigOptics(), "--true");
  const Sensitivity result = analyseSensitivity(applyVariation(rig, fresh, "--assumed", nullptr),
                                                applyVariation(rig, sea, "--true", nullptr), 0.5, Channel::kGreen);
  EXPECT_LT(result.projection_px.centre, 0.01);
  EXPECT_GT(result.projection_px.corner, 0.5);  // salt raises the index by about 0.0065
  EXPECT_GT(result.triangulation_mm.max, 0.1);
  // A thinner port than assumed is a distance-dependent error too.
  const OpticsVariation thick = parseOpticsVariation("port_thickness_mm=12", defaultRigOptics(), "--assumed");
  const OpticsVariation thin = parseOpticsVariation("port_thickness_mm=10", defaultRigOptics(), "--true");
  EXPECT_GT(analyseSensitivity(applyVariation(rig, thick, "--assumed", nullptr), applyVariation(rig, thin, "--true", nullptr), 0.3,
                               Channel::kGreen).projection_px.corner, 0.1);
  EXPECT_THROW(parseOpticsVariation("salinity=3", defaultRigOptics(), "--true"), InputError);
  EXPECT_THROW(parseOpticsVariation("port_thickness_mm=0", defaultRigOptics(), "--true"), InputError);
  EXPECT_THROW(parseOpticsVariation("salinity_psu=abc", defaultRigOptics(), "--true"), InputError);
}

TEST(ChromaticAberration, GrowsFromNothingAtTheCentreToPixelsAtTheCorners) {
  const StereoRig rig = defaultRig();
  const ImageStatistics offset = redBlueOffset(rig.left, 0.5);
  EXPECT_LT(offset.centre, 0.01);
  EXPECT_GT(offset.corner, 1.0);
  EXPECT_GT(offset.corner, offset.edge);
}

TEST(BenchProjection, ReportsExactnessOfEveryScheme) {
  const ProjectionBenchmark result = benchmarkProjection(20000, 1);
  EXPECT_EQ(result.points, 20000);
  EXPECT_LE(result.refractive_max_error_px, 1e-9);
  EXPECT_LE(result.pinhole_max_error_px, 1e-9);
  EXPECT_LE(result.gauss_newton_max_error_px, 1e-6);
  EXPECT_GT(result.refractive_ns, 0);
  EXPECT_GT(result.batch_points_per_s, 0);
  const std::string json = toJson(result);
  for (const char* key : {"refractive_ns", "pinhole_ns", "gauss_newton_ns", "refractive_max_error_px",
                          "gauss_newton_max_error_px", "batch_points_per_s"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace hullmap::cli
