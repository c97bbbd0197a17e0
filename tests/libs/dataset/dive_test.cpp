// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/dive.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "core/error.h"

namespace hullmap {
namespace {

constexpr const char* kDive = R"({
  "format": "hullmap-dive/1",
  "rig": "rig.json",
  "ctd_log": "ctd.csv",
  "images": {"encoding": "bayer_rggb", "bit_depth": 16},
  "frames": [
    {"timestamp_s": 0.0, "left": "left/000000.png", "right": "right/000000.png"},
    {"timestamp_s": 0.1, "left": "left/000001.png", "right": "right/000001.png"}
  ],
  "navigation": {"depth_csv": "nav/depth.csv", "poses_tum": "nav/poses.txt"}
})";

TEST(Dive, ReadsTheDocumentedFormatAndWritesItBack) {
  const Dive dive = parseDiveJson(kDive, "dive.json");
  EXPECT_EQ(dive.rig, "rig.json");
  EXPECT_EQ(dive.ctd_log, "ctd.csv");
  EXPECT_EQ(dive.encoding, ImageEncoding::kBayerRggb);
  EXPECT_EQ(channelsOf(dive.encoding), 1);
  EXPECT_EQ(dive.bit_depth, 16);
  ASSERT_EQ(dive.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(dive.frames[1].timestamp_s, 0.1);
  EXPECT_EQ(dive.frames[1].right, "right/000001.png");
  EXPECT_EQ(dive.navigation.poses_tum, "nav/poses.txt");
  EXPECT_TRUE(dive.navigation.dvl_csv.empty());
  EXPECT_FALSE(dive.optics);
  const Dive reread = parseDiveJson(diveToJson(dive), "written.json");
  EXPECT_EQ(diveToJson(reread), diveToJson(dive));
}

TEST(Dive, NamesTheWrongField) {
  auto message = [](const std::string& text) -> std::string {
    try {
      parseDiveJson(text, "dive.json");
    } catch (const InputError& error) {
      return error.what();
    }
    return "(no error)";
  };
  std::string text = kDive;
  EXPECT_NE(message(std::string(text).replace(text.find("bayer_rggb"), 10, "bayer_xxxx")).find("images.encoding"), std::string::npos);
  EXPECT_NE(message(std::string(text).replace(text.find("16"), 2, "12")).find("images.bit_depth: must be 8 or 16"), std::string::npos);
  EXPECT_NE(message(std::string(text).replace(text.find("\"left\": \"left/000001.png\""), 6, "\"lft\"")).find("frames[1].lft: unknown key"), std::string::npos);
  EXPECT_NE(message(std::string(text).replace(text.find("hullmap-dive/1"), 14, "hullmap-dive/9")).find("format"), std::string::npos);
  EXPECT_NE(message("{").find("not valid JSON"), std::string::npos);
}

TEST(Dive, WritesTimestampsToTheNanosecond) {
  // Times summed frame by frame, as a simulator or a logger keeps them:
  // 0.1 + 0.1 + 0.1 is 0.30000000000000004.
  Dive dive;
  double time = 0;
  for (int i = 0; i < 10; ++i, time += 0.1) {
    dive.frames.push_back({time, "left/" + frameFileStem(i) + ".png", "right/" + frameFileStem(i) + ".png"});
  }
  dive.frames.push_back({1000.123456789, "left/a.png", "right/a.png"});
  const std::string json = diveToJson(dive);
  EXPECT_EQ(json.find("0.30000000000000004"), std::string::npos) << json;
  EXPECT_EQ(json.find("0.7999999999999999"), std::string::npos) << json;
  EXPECT_NE(json.find("\"timestamp_s\": 0.3\n"), std::string::npos) << json;
  EXPECT_NE(json.find("\"timestamp_s\": 1000.123456789\n"), std::string::npos) << json;
  // Read back, each is the number a trajectory's %.9f time reads as.
  const Dive reread = parseDiveJson(json, "dive.json");
  for (size_t i = 0; i < dive.frames.size(); ++i) {
    char tum[32];
    std::snprintf(tum, sizeof tum, "%.9f", dive.frames[i].timestamp_s);
    EXPECT_EQ(reread.frames[i].timestamp_s, std::strtod(tum, nullptr)) << tum;
  }
}

}  // namespace
}  // namespace hullmap
