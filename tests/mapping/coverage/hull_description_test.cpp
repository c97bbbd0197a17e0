// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/hull_description.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"

namespace hullmap {
namespace {

class HullDescriptionFile : public testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (folder_ / name).string();
    writeFileAtomically(path, text);
    return path;
  }
  void SetUp() override { std::filesystem::create_directories(folder_); }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  std::filesystem::path folder_ = std::filesystem::temp_directory_path() / ("hull_description_test_" + std::to_string(getpid()));
};

TEST_F(HullDescriptionFile, ReadsTheSimulatorsHullWithItsSeaChestAndAHandWrittenOneWithNicheAreas) {
  const HullDescription simulated = readHullDescription(write("simulated.json", R"({
    "format": "hullmap-simulated-hull/1", "length_m": 30, "half_beam_m": 6, "draft_m": 5, "bilge_radius_m": 1.5,
    "mesh": "hull_mesh.ply", "sea_chest": {"x_m": [10.9, 11.5], "s_m": [2.75, 3.15], "recess_m": 0.04}})"));
  EXPECT_DOUBLE_EQ(simulated.form.half_beam_m, 6);
  ASSERT_EQ(simulated.niche_areas.size(), 1u);
  EXPECT_EQ(simulated.niche_areas[0].name, "sea chest");
  EXPECT_TRUE(simulated.niche_areas[0].contains(11, 3));
  const HullDescription written = readHullDescription(write("written.json", R"({
    "format": "hullmap-hull/1", "length_m": 120, "half_beam_m": 10, "draft_m": 7, "bilge_radius_m": 2,
    "niche_areas": [{"name": "bow thruster", "x_m": [110, 112], "s_m": [4, 6]}]})"));
  ASSERT_EQ(written.niche_areas.size(), 1u);
  EXPECT_EQ(written.niche_areas[0].name, "bow thruster");
}

TEST_F(HullDescriptionFile, NamesTheFileAndTheFieldThatIsWrong) {
  const auto problem = [&](const std::string& text) {
    const std::string path = write("bad.json", text);
    try {
      readHullDescription(path);
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(path), std::string::npos) << error.what();
      std::filesystem::remove(path);
      return std::string(error.what());
    }
    std::filesystem::remove(path);
    return std::string("accepted");
  };
  EXPECT_NE(problem(R"({"format": "hullmap-hull/1", "length_m": 30, "half_beam_m": 6, "draft_m": 5, "bilge_radius_m": 9})")
                .find("bilge_radius_m"),
            std::string::npos);
  EXPECT_NE(problem(R"({"format": "hullmap-hull/1", "length_m": 30, "half_beam_m": 6, "draft_m": 5})").find("bilge_radius_m: missing"),
            std::string::npos);
  EXPECT_NE(problem(R"({"format": "hullmap-hull/1", "length_m": 30, "half_beam_m": 6, "draft_m": 5, "bilge_radius_m": 1,
                        "niche_areas": [{"name": "grating", "x_m": [3, 2], "s_m": [1, 2]}]})")
                .find("niche_areas[0]"),
            std::string::npos);
  EXPECT_NE(problem(R"({"format": "a-ship/1"})").find("format"), std::string::npos);
}

}  // namespace
}  // namespace hullmap
