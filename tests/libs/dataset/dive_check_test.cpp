// SPDX-License-Identifier: GPL-3.0-or-later
// dive check and dive init on real folders: a sound dive, then damaged copies.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/dive.h"
#include "dataset/dive_check.h"
#include "dataset/dive_init.h"
#include "support/temporary_folder.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

class DiveFolder : public testing_support::TemporaryFolderTest {
 protected:
  void SetUp() override {
    TemporaryFolderTest::SetUp();
    fs::create_directories(root_ / "cam0");
    fs::create_directories(root_ / "cam1");
    for (int i = 0; i < 3; ++i) {
      writeImage(root_ / "cam0" / ("frame" + std::to_string(i) + ".png"), 1024, 768, CV_8UC3);
      writeImage(root_ / "cam1" / ("frame" + std::to_string(i) + ".png"), 1024, 768, CV_8UC3);
    }
    writeImage(root_ / "cam1" / "orphan.png", 1024, 768, CV_8UC3);
    DiveInitOptions options;
    options.left_folder = (root_ / "cam0").string();
    options.right_folder = (root_ / "cam1").string();
    options.rig = "default";
    options.fps = 10;
    options.output_folder = dive().string();
    report_ = initDive(options);
  }

  static void writeImage(const fs::path& path, int width, int height, int type) {
    fs::create_directories(path.parent_path());
    cv::Mat image(height, width, type);
    cv::randu(image, 0, 255);
    ASSERT_TRUE(cv::imwrite(path.string(), image));
  }
  fs::path dive() const { return root_ / "dive"; }

  // The problems of the dive after `damage`, as "file: reason" lines.
  std::string problemsAfter(const std::function<void(Dive&)>& damage) {
    Dive edited = readDive(dive().string());
    damage(edited);
    writeFileAtomically((dive() / kDiveFileName).string(), diveToJson(edited));
    std::string text;
    for (const DiveProblem& problem : checkDive(dive().string())) text += problem.file + ": " + problem.reason + "\n";
    return text;
  }

  DiveInitReport report_;
};

TEST_F(DiveFolder, InitPairsByNameAndListsTheRest) {
  ASSERT_EQ(report_.dive.frames.size(), 3u);
  EXPECT_DOUBLE_EQ(report_.dive.frames[2].timestamp_s, 0.2);
  ASSERT_EQ(report_.unmatched.size(), 1u);
  EXPECT_NE(report_.unmatched.front().find("orphan.png"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dive() / "left" / "000002.png"));
  EXPECT_TRUE(checkDive(dive().string()).empty());
  // An existing folder is never written into.
  DiveInitOptions again;
  again.left_folder = (root_ / "cam0").string();
  again.right_folder = (root_ / "cam1").string();
  again.fps = 10;
  again.output_folder = dive().string();
  EXPECT_THROW(initDive(again), InputError);
}

TEST_F(DiveFolder, InitPairsNumericNamesByTimestamp) {
  fs::create_directories(root_ / "t0");
  fs::create_directories(root_ / "t1");
  writeImage(root_ / "t0" / "1000.1000.png", 64, 48, CV_8UC1);
  writeImage(root_ / "t1" / "1000.1004.png", 64, 48, CV_8UC1);
  writeImage(root_ / "t0" / "1000.2000.png", 64, 48, CV_8UC1);
  writeImage(root_ / "t1" / "1000.2500.png", 64, 48, CV_8UC1);  // 50 ms off: no partner
  DiveInitOptions options;
  options.left_folder = (root_ / "t0").string();
  options.right_folder = (root_ / "t1").string();
  options.output_folder = (root_ / "timed").string();
  const DiveInitReport report = initDive(options);
  ASSERT_EQ(report.dive.frames.size(), 1u);
  EXPECT_DOUBLE_EQ(report.dive.frames[0].timestamp_s, 1000.1);
  EXPECT_EQ(report.dive.encoding, ImageEncoding::kMono);
  EXPECT_EQ(report.unmatched.size(), 2u);
}

TEST_F(DiveFolder, InitOrdersFramesNaturallyFollowsLinksAndTouchesNothingElse) {
  fs::create_directories(root_ / "n0");
  fs::create_directories(root_ / "n1");
  for (const char* name : {"img1", "img2", "img10"}) {
    writeImage(root_ / "raw" / (std::string(name) + ".png"), 32, 24, CV_8UC1);
    // The left folder holds relative symbolic links to the raw images.
    fs::create_symlink(fs::path("..") / "raw" / (std::string(name) + ".png"), root_ / "n0" / (std::string(name) + ".png"));
    writeImage(root_ / "n1" / (std::string(name) + ".png"), 32, 24, CV_8UC1);
  }
  fs::create_directories(root_ / ".natural.staging-keep");  // looks like a staging folder, is the user's
  DiveInitOptions options;
  options.left_folder = (root_ / "n0").string();
  options.right_folder = (root_ / "n1").string();
  options.fps = 1;
  options.output_folder = (root_ / "natural").string() + "/";
  const DiveInitReport report = initDive(options);
  ASSERT_EQ(report.dive.frames.size(), 3u);
  // img10 comes last: frame 2, at 2 s.
  EXPECT_TRUE(fs::equivalent(root_ / "natural" / report.dive.frames[2].left, root_ / "raw" / "img10.png"));
  EXPECT_DOUBLE_EQ(report.dive.frames[2].timestamp_s, 2.0);
  // Small test images differ from the rig's size, but none is missing (a
  // linked symbolic link would dangle).
  for (const DiveProblem& problem : checkDive((root_ / "natural").string())) {
    EXPECT_EQ(problem.reason.find("missing"), std::string::npos) << problem.file << ": " << problem.reason;
  }
  EXPECT_TRUE(fs::is_directory(root_ / ".natural.staging-keep"));
  int staging_left = 0;
  for (const auto& entry : fs::directory_iterator(root_)) {
    staging_left += entry.path().filename().string().find(".staging-") != std::string::npos;
  }
  EXPECT_EQ(staging_left, 1);  // only the user's own folder
}

TEST_F(DiveFolder, CheckNamesEveryKindOfDamage) {
  // Missing, truncated, unreadable and mis-sized images.
  fs::remove(dive() / "left" / "000000.png");
  {
    const std::string bytes = readFile((dive() / "right" / "000000.png").string());
    fs::remove(dive() / "right" / "000000.png");  // a hard link: do not damage the original
    std::ofstream(dive() / "right" / "000000.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  fs::remove(dive() / "left" / "000001.png");
  std::ofstream(dive() / "left" / "000001.png") << "not an image";
  fs::remove(dive() / "right" / "000001.png");
  writeImage(dive() / "right" / "000001.png", 640, 480, CV_8UC3);
  const std::string problems = problemsAfter([](Dive& d) {
    d.frames[2].timestamp_s = d.frames[1].timestamp_s;   // duplicate
    d.frames.push_back({0.05, "left/000002.png", "../../outside.png"});  // back in time, reused, escaping
  });
  for (const char* expected : {"left/000000.png: missing", "right/000000.png: truncated PNG",
                               "left/000001.png: not a PNG or JPEG file",
                               "right/000001.png: is 640x480, the rig's camera 1024x768",
                               "frames[2]: duplicate timestamp", "frames[3]: timestamp goes back in time",
                               "left/000002.png: also used by frame 2", "'../../outside.png' escapes the dive folder"}) {
    EXPECT_NE(problems.find(expected), std::string::npos) << "expected '" << expected << "' in\n" << problems;
  }
  // The originals were not touched.
  EXPECT_TRUE(fs::is_regular_file(root_ / "cam0" / "frame0.png"));
  EXPECT_GT(fs::file_size(root_ / "cam1" / "frame0.png"), 1000u);
}

TEST_F(DiveFolder, CheckComparesEncodingDepthAndTheCtdLog) {
  std::ofstream(dive() / "ctd.csv") << "time_s,temperature_c,salinity_psu,depth_m\n0,15,35,2\n0.15,15,35,3\n";
  const std::string problems = problemsAfter([](Dive& d) {
    d.bit_depth = 16;
    d.encoding = ImageEncoding::kMono;
    d.ctd_log = "ctd.csv";
  });
  EXPECT_NE(problems.find("is 8 bit, dive.json says 16"), std::string::npos) << problems;
  EXPECT_NE(problems.find("has 3 channels, encoding mono has 1"), std::string::npos) << problems;
  EXPECT_NE(problems.find("frames[2]: timestamp lies outside the CTD log"), std::string::npos) << problems;
  EXPECT_NE(checkDive((root_ / "nowhere").string()).front().reason.find("cannot open"), std::string::npos);
  // A dive's own environment must be computable, not only well formed.
  const std::string hot = problemsAfter([](Dive& d) {
    d.ctd_log.clear();
    d.optics = loadRigWithOptics("default").optics;
    d.optics->environment.water.temperature_c = 500;
  });
  EXPECT_NE(hot.find("dive.json: "), std::string::npos) << hot;
  EXPECT_NE(hot.find("temperature"), std::string::npos) << hot;
}

}  // namespace
}  // namespace hullmap
