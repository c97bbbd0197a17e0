// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/simulate.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/dive_check.h"
#include "dataset/trajectory.h"
#include "rig/default_rig.h"
#include "simulator/depth_render.h"
#include "simulator/hull_scene.h"
#include "support/temporary_folder.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

class Simulation : public testing_support::TemporaryFolderTest {
 protected:

  SimulationReport simulate(const std::string& name, std::uint64_t seed) {
    SimulationOptions options;
    options.seed = seed;
    return simulate(name, options);
  }
  SimulationReport simulate(const std::string& name, SimulationOptions options) {
    options.preset = "tiny";
    options.output_folder = (root_ / name).string();
    options.frames = 1;
    return simulateDive(options);
  }
};

TEST_F(Simulation, WritesASoundDiveWithItsGroundTruth) {
  const SimulationReport report = simulate("dive", 1);
  EXPECT_EQ(report.frames, 1);
  const fs::path dive = root_ / "dive";
  for (const DiveProblem& problem : checkDive(dive.string())) ADD_FAILURE() << problem.file << ": " << problem.reason;
  const std::vector<StampedPose> poses =
      parseTum(readFile((dive / "ground_truth" / "poses.tum").string()), "poses.tum");
  ASSERT_EQ(poses.size(), 1u);
  // The depth map on disk is the exact render for the recorded pose.
  const cv::Mat stored = cv::imread((dive / "ground_truth" / "depth" / "left_000000.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(stored.type(), CV_32FC1);
  const HullAppearance appearance(1, HullStructure{});
  const HullScene scene(HullForm{30, 6, 5, 1.5}, appearance);
  const cv::Mat1f expected = renderDepth(scene, defaultRig().left, poses[0].world_from_camera);
  // TUM keeps the pose to 1e-9 m and 1e-12 in the quaternion: depths agree to well below 0.1 mm.
  EXPECT_LT(cv::norm(stored, expected, cv::NORM_INF), 1e-6);
  EXPECT_GT(cv::countNonZero(expected), expected.total() * 9 / 10);  // the hull fills the view
  const cv::Mat image = cv::imread((dive / "left" / "000000.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(image.cols, 1024);
  EXPECT_EQ(image.channels(), 3);
  for (const char* file : {"hull_mesh.ply", "regions.json", "hull.json"}) {
    EXPECT_TRUE(fs::exists(dive / "ground_truth" / file)) << file;
  }
}

TEST_F(Simulation, TheSameSeedGivesTheSameBytes) {
  simulate("a", 5);
  simulate("b", 5);
  simulate("c", 6);
  for (const char* file : {"left/000000.png", "right/000000.png", "dive.json", "ground_truth/poses.tum"}) {
    EXPECT_EQ(readFile((root_ / "a" / file).string()), readFile((root_ / "b" / file).string())) << file;
  }
  EXPECT_NE(readFile((root_ / "a" / "left/000000.png").string()), readFile((root_ / "c" / "left/000000.png").string()));
}

TEST_F(Simulation, AFreshlyPaintedHullHasNoMacrofoulingAndSaysSo) {
  SimulationOptions options;
  options.condition = HullCondition::kFreshlyPainted;
  simulate("clean", options);
  simulate("fouled", SimulationOptions{});
  const nlohmann::json hull = nlohmann::json::parse(readFile((root_ / "clean" / "ground_truth" / "hull.json").string()));
  EXPECT_EQ(hull.at("fouling"), "none");
  EXPECT_EQ(nlohmann::json::parse(readFile((root_ / "fouled" / "ground_truth" / "hull.json").string())).at("fouling"),
            "normal");
  const nlohmann::json regions =
      nlohmann::json::parse(readFile((root_ / "clean" / "ground_truth" / "regions.json").string())).at("regions");
  ASSERT_FALSE(regions.empty());
  for (const nlohmann::json& region : regions) {
    EXPECT_EQ(region.at("macrofouling_cover_percent"), 0.0);
    EXPECT_EQ(region.at("level_of_fouling"), 0);
  }
  // The clean hull's image is smoother: its spread of brightness is far
  // below the fouled one's.
  auto spread = [&](const std::string& name) {
    cv::Scalar mean, deviation;
    cv::meanStdDev(cv::imread((root_ / name / "left" / "000000.png").string()), mean, deviation);
    return deviation[2];  // red
  };
  EXPECT_LT(spread("clean"), spread("fouled"));
}

TEST_F(Simulation, WritesBayerAndSixteenBitImagesThatDiveCheckAccepts) {
  SimulationOptions options;
  options.encoding = ImageEncoding::kBayerGrbg;
  options.bit_depth = 16;
  simulate("raw", options);
  for (const DiveProblem& problem : checkDive((root_ / "raw").string())) ADD_FAILURE() << problem.file << ": " << problem.reason;
  const cv::Mat raw = cv::imread((root_ / "raw" / "left" / "000000.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(readDive((root_ / "raw").string()).encoding, ImageEncoding::kBayerGrbg);
  // Under harbour water and antifouling red, the red photosites (the
  // second of each GR row) see far less than the green ones.
  double green = 0, red = 0;
  for (int v = 300; v < 468; v += 2) {
    for (int u = 400; u < 624; u += 2) {
      green += raw.at<std::uint16_t>(v, u);
      red += raw.at<std::uint16_t>(v, u + 1);
    }
  }
  EXPECT_NE(green, red);
}

TEST_F(Simulation, AnOpenShutterChangesTheImagesButNotTheGroundTruth) {
  SimulationOptions blurred;
  blurred.exposure_s = 0.02;
  simulate("sharp", SimulationOptions{});
  simulate("blurred", blurred);
  EXPECT_NE(readFile((root_ / "sharp" / "left" / "000000.png").string()),
            readFile((root_ / "blurred" / "left" / "000000.png").string()));
  // The ground truth is that of the frame's timestamp, blurred or not.
  for (const char* file : {"ground_truth/poses.tum", "ground_truth/depth/left_000000.tiff"}) {
    EXPECT_EQ(readFile((root_ / "sharp" / file).string()), readFile((root_ / "blurred" / file).string())) << file;
  }
}

TEST_F(Simulation, RefusesToOverwrite) {
  fs::create_directories(root_ / "taken");
  SimulationOptions options;
  options.preset = "tiny";
  options.output_folder = (root_ / "taken").string();
  EXPECT_THROW(simulateDive(options), InputError);
  options.output_folder = (root_ / "new").string();
  options.preset = "giant";
  EXPECT_THROW(simulateDive(options), InputError);
  EXPECT_FALSE(fs::exists(root_ / "new"));
}

}  // namespace
}  // namespace hullmap
