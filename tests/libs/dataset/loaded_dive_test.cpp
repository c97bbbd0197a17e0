// SPDX-License-Identifier: GPL-3.0-or-later
// loadDive: every stage's reader refuses what `dive check` refuses, and
// gives each frame its own water.
#include "dataset/loaded_dive.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/dive_init.h"
#include "support/temporary_folder.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

class LoadedDiveTest : public testing_support::TemporaryFolderTest {
 protected:
  void SetUp() override {
    TemporaryFolderTest::SetUp();
    for (const char* side : {"cam0", "cam1"}) {
      for (int i = 0; i < 3; ++i) writeImage(root_ / side / ("frame" + std::to_string(i) + ".png"), CV_8UC3);
    }
    std::ofstream(root_ / "ctd.csv") << "time_s,temperature_c,salinity_psu,depth_m\n0,10,35,2\n0.2,20,35,2\n";
    DiveInitOptions options;
    options.left_folder = (root_ / "cam0").string();
    options.right_folder = (root_ / "cam1").string();
    options.ctd_log = (root_ / "ctd.csv").string();
    options.fps = 10;
    options.output_folder = dive().string();
    initDive(options);
  }

  static void writeImage(const fs::path& path, int type) {
    fs::create_directories(path.parent_path());
    cv::Mat image(768, 1024, type);
    cv::randu(image, 0, 255);
    ASSERT_TRUE(cv::imwrite(path.string(), image));
  }
  fs::path dive() const { return root_ / "dive"; }

  // loadDive's error after `damage` to dive.json, or "(loaded)".
  std::string refusalAfter(const std::function<void(Dive&)>& damage) {
    Dive edited = readDive(dive().string());
    damage(edited);
    writeFileAtomically((dive() / kDiveFileName).string(), diveToJson(edited));
    try {
      loadDive(dive().string());
    } catch (const InputError& error) {
      return error.what();
    }
    return "(loaded)";
  }

};

TEST_F(LoadedDiveTest, GivesEveryFrameTheWaterOfItsTime) {
  const LoadedDive loaded = loadDive(dive().string());
  ASSERT_EQ(loaded.dive.frames.size(), 3u);
  ASSERT_TRUE(loaded.ctd);
  const std::optional<Media> first = loaded.mediaAt(0, nullptr), last = loaded.mediaAt(2, nullptr);
  ASSERT_TRUE(first && last);
  // 10 K warmer: water's index drops by about 1e-3.
  EXPECT_GT((*first)[Channel::kGreen].water - (*last)[Channel::kGreen].water, 5e-4);
  EXPECT_EQ(loaded.readImage(1, false).cols, 1024);
}

TEST_F(LoadedDiveTest, RefusesWhatDiveCheckRefuses) {
  auto expectRefused = [&](const std::string& refusal, const std::string& expected) {
    EXPECT_NE(refusal.find(expected), std::string::npos) << "expected '" << expected << "' in\n" << refusal;
  };
  expectRefused(refusalAfter([](Dive& d) { d.frames[0].left = "../cam0/frame0.png"; }), "escapes the dive folder");
  expectRefused(refusalAfter([&](Dive& d) { d.frames[0].left = (root_ / "cam0" / "frame0.png").string(); }),
                "escapes the dive folder");
  fs::create_symlink(root_ / "cam0" / "frame1.png", dive() / "left" / "outside.png");
  expectRefused(refusalAfter([](Dive& d) { d.frames[0].left = "left/outside.png"; }), "escapes the dive folder");
  expectRefused(refusalAfter([](Dive& d) { d.bit_depth = 16; }), "is 8 bit, dive.json says 16");
  expectRefused(refusalAfter([](Dive& d) { d.encoding = ImageEncoding::kBayerRggb; }), "has 3 channels");
  expectRefused(refusalAfter([](Dive& d) { std::swap(d.frames[0].timestamp_s, d.frames[1].timestamp_s); }),
                "timestamp goes back in time");
  expectRefused(refusalAfter([](Dive& d) { d.frames.clear(); }), "no frames");
  std::ofstream(dive() / "ctd.csv") << "time_s,temperature_c,salinity_psu,depth_m\n0,10,35,2\n0.2,nan,35,2\n";
  expectRefused(refusalAfter([](Dive&) {}), "temperature_c is not a finite number");
}

TEST_F(LoadedDiveTest, NamesEveryProblemAtOnce) {
  writeImage(root_ / "grey.png", CV_8UC1);
  fs::remove(dive() / "right" / "000002.png");
  fs::copy_file(root_ / "grey.png", dive() / "right" / "000002.png");
  const std::string refusal = refusalAfter([](Dive& d) { d.frames[1].right = "/etc/passwd"; });
  EXPECT_NE(refusal.find("2 problems"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("'/etc/passwd' escapes the dive folder"), std::string::npos) << refusal;
  EXPECT_NE(refusal.find("right/000002.png: has 1 channels"), std::string::npos) << refusal;
}

TEST_F(LoadedDiveTest, RefusesACtdLogWithNothingToComputeIndicesFrom) {
  // A rig of plain media: no environment the log's water could change.
  writeRigFile(loadRig("default"), (dive() / "media-rig.json").string());
  const std::string refusal = refusalAfter([](Dive& d) { d.rig = "media-rig.json"; });
  EXPECT_NE(refusal.find("a CTD log needs an environment"), std::string::npos) << refusal;
}

TEST_F(LoadedDiveTest, ReadingAFrameChecksItsImageAgain) {
  const LoadedDive loaded = loadDive(dive().string());
  fs::remove(dive() / "left" / "000001.png");
  writeImage(dive() / "left" / "000001.png", CV_16UC3);
  EXPECT_THROW(loaded.readImage(1, true), InputError);
}

}  // namespace
}  // namespace hullmap
