// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace hullmap::cli {

// A reviewer's rating of one region of the hull (the coverage report's
// regions): the Level of Fouling (Floerl et al. 2005, 0 to 5), the IMO
// 2023 guidelines' rating (0 to 4, as the issue reports them), and a note.
struct RegionRating {
  int region = 0;
  std::string name;
  std::optional<int> level_of_fouling, imo_rating;
  std::string note;
};

// Reads a ratings file as the review page downloads it ("format":
// "hullmap-ratings/1", README, "The review page"). `region_names` are the
// coverage report's regions by number: a rating of any other region, a
// rank out of its scale or a region rated twice is an InputError naming
// the file and the entry.
std::vector<RegionRating> readRatings(const std::string& path, const std::map<int, std::string>& region_names);

nlohmann::json ratingsJson(const std::vector<RegionRating>& ratings);

// The whole vessel, open hull and niche areas apart: regions rated, the
// worst region's Level of Fouling and IMO rating (the rule inspectors act
// on), and the share of the rated area seen (the report's area_seen_m2 of
// each region) at each Level of Fouling. `coverage_regions` is the
// coverage report's "regions".
nlohmann::json summariseRatings(const std::vector<RegionRating>& ratings, const nlohmann::json& coverage_regions);

}  // namespace hullmap::cli
