// SPDX-License-Identifier: GPL-3.0-or-later
#include "review_ratings.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <unistd.h>

#include "core/atomic_file.h"
#include "core/error.h"

namespace hullmap::cli {
namespace {

const nlohmann::json kRegions = nlohmann::json::parse(R"([
  {"region": 0, "name": "sea chest", "niche_area": true, "area_seen_m2": 0.2},
  {"region": 902, "name": "x 9-10 m, s 1-2 m", "niche_area": false, "area_seen_m2": 0.1},
  {"region": 903, "name": "x 9-10 m, s 2-3 m", "niche_area": false, "area_seen_m2": 0.3},
  {"region": 1003, "name": "x 10-11 m, s 2-3 m", "niche_area": false, "area_seen_m2": 1.0}])");

std::map<int, std::string> names() {
  std::map<int, std::string> result;
  for (const nlohmann::json& region : kRegions) result[region.at("region")] = region.at("name");
  return result;
}

std::string written(const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("review_ratings_test_" + std::to_string(getpid()) + ".json")).string();
  std::filesystem::remove(path);
  writeFileAtomically(path, text);
  return path;
}

TEST(ReviewRatings, SummariseTheWorstRegionAndTheRatedAreaPerRatingNicheAreasApart) {
  const std::string path = written(R"({"format": "hullmap-ratings/1", "dive": "demo", "model": "model.glb", "ratings": [
    {"region": 0, "name": "sea chest", "level_of_fouling": 5, "imo_rating": 4, "note": "grating full of barnacles"},
    {"region": 902, "level_of_fouling": 2, "imo_rating": 2},
    {"region": 903, "level_of_fouling": 3, "imo_rating": null, "note": ""},
    {"region": 1003, "level_of_fouling": null, "imo_rating": null}]})");
  const std::vector<RegionRating> ratings = readRatings(path, names());
  std::filesystem::remove(path);
  ASSERT_EQ(ratings.size(), 4u);
  EXPECT_EQ(ratings[1].name, "x 9-10 m, s 1-2 m");  // named by the coverage report
  EXPECT_EQ(ratings[0].note, "grating full of barnacles");
  const nlohmann::json summary = summariseRatings(ratings, kRegions);
  const nlohmann::json& hull = summary.at("open_hull");
  EXPECT_EQ(hull.at("regions"), 3);
  EXPECT_EQ(hull.at("regions_rated"), 2);
  EXPECT_EQ(hull.at("worst_level_of_fouling"), 3);
  EXPECT_EQ(hull.at("worst_imo_rating"), 2);
  EXPECT_DOUBLE_EQ(hull.at("area_rated_m2").get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(hull.at("level_of_fouling_area_share").at("3").get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(hull.at("level_of_fouling_area_share").at("2").get<double>(), 0.25);
  EXPECT_EQ(summary.at("niche_areas").at("worst_level_of_fouling"), 5);
  EXPECT_EQ(summary.at("niche_areas").at("worst_imo_rating"), 4);
}

TEST(ReviewRatings, NameTheFileAndTheEntryThatIsWrong) {
  const auto problem = [](const std::string& ratings) {
    const std::string path = written(R"({"format": "hullmap-ratings/1", "ratings": )" + ratings + "}");
    std::string message = "accepted";
    try {
      readRatings(path, names());
    } catch (const InputError& error) {
      message = error.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
    }
    std::filesystem::remove(path);
    return message;
  };
  EXPECT_NE(problem(R"([{"region": 903, "level_of_fouling": 6}])").find("ratings[0].level_of_fouling"), std::string::npos);
  EXPECT_NE(problem(R"([{"region": 903, "imo_rating": 5}])").find("ratings[0].imo_rating"), std::string::npos);
  EXPECT_NE(problem(R"([{"region": 904, "level_of_fouling": 1}])").find("not a region of the coverage report"),
            std::string::npos);
  EXPECT_NE(problem(R"([{"region": 903}, {"region": 903}])").find("rated twice"), std::string::npos);
  EXPECT_NE(problem(R"([{"region": 903, "level_of_fouling": 2.5}])").find("whole number"), std::string::npos);
}

}  // namespace
}  // namespace hullmap::cli
