// SPDX-License-Identifier: GPL-3.0-or-later
#include "review_ratings.h"

#include <algorithm>
#include <set>

#include "core/atomic_file.h"
#include "core/json_field.h"

namespace hullmap::cli {
namespace {

// A rank from 0 to `highest`, or none where the field is null or absent.
std::optional<int> rank(const JsonField& field, int highest) {
  if (field.value().is_null()) return std::nullopt;
  if (!field.value().is_number_integer()) field.fail("must be a whole number from 0 to " + std::to_string(highest) + ", or null");
  const int value = field.value().get<int>();
  if (value < 0 || value > highest) field.fail("must lie from 0 to " + std::to_string(highest) + ", got " + std::to_string(value));
  return value;
}

}  // namespace

std::vector<RegionRating> readRatings(const std::string& path, const std::map<int, std::string>& region_names) {
  const nlohmann::json json = parseJsonStrictly(readFile(path), path);
  const JsonField root(json, "", path);
  root.expectObject({"format", "dive", "model", "ratings"});
  if (root.required("format").string() != "hullmap-ratings/1") root.child("format").fail("must be hullmap-ratings/1");
  const JsonField list = root.required("ratings");
  if (!list.value().is_array()) list.fail("must be an array");
  std::vector<RegionRating> ratings;
  std::set<int> seen;
  for (size_t i = 0; i < list.value().size(); ++i) {
    const JsonField entry(list.value()[i], list.path() + "[" + std::to_string(i) + "]", path);
    entry.expectObject({"region", "name", "level_of_fouling", "imo_rating", "note"});
    const JsonField region = entry.required("region");
    if (!region.value().is_number_integer()) region.fail("must be a region's number");
    RegionRating rating;
    rating.region = region.value().get<int>();
    const auto known = region_names.find(rating.region);
    if (known == region_names.end()) region.fail(std::to_string(rating.region) + " is not a region of the coverage report");
    if (!seen.insert(rating.region).second) region.fail(std::to_string(rating.region) + " is rated twice");
    rating.name = known->second;
    rating.level_of_fouling = rank(entry.child("level_of_fouling"), 5);
    rating.imo_rating = rank(entry.child("imo_rating"), 4);
    if (entry.has("note")) rating.note = entry.child("note").string();
    ratings.push_back(rating);
  }
  return ratings;
}

nlohmann::json ratingsJson(const std::vector<RegionRating>& ratings) {
  nlohmann::json list = nlohmann::json::array();
  const auto optional = [](const std::optional<int>& value) { return value ? nlohmann::json(*value) : nlohmann::json(); };
  for (const RegionRating& rating : ratings) {
    list.push_back({{"region", rating.region},
                    {"name", rating.name},
                    {"level_of_fouling", optional(rating.level_of_fouling)},
                    {"imo_rating", optional(rating.imo_rating)},
                    {"note", rating.note}});
  }
  return list;
}

nlohmann::json summariseRatings(const std::vector<RegionRating>& ratings, const nlohmann::json& coverage_regions) {
  std::map<int, const RegionRating*> rating_of;
  for (const RegionRating& rating : ratings) rating_of[rating.region] = &rating;
  nlohmann::json summary;
  for (const bool niche : {false, true}) {
    int regions = 0, rated = 0;
    std::optional<int> worst_lof, worst_imo;
    double area_rated = 0;
    std::vector<double> area_at(6, 0.0);
    for (const nlohmann::json& region : coverage_regions) {
      if (region.at("niche_area").get<bool>() != niche) continue;
      ++regions;
      const auto found = rating_of.find(region.at("region").get<int>());
      if (found == rating_of.end()) continue;
      const RegionRating& rating = *found->second;
      if (rating.imo_rating) worst_imo = std::max(worst_imo.value_or(0), *rating.imo_rating);
      if (!rating.level_of_fouling) continue;
      ++rated;
      worst_lof = std::max(worst_lof.value_or(0), *rating.level_of_fouling);
      const double area = region.at("area_seen_m2").get<double>();
      area_at[*rating.level_of_fouling] += area;
      area_rated += area;
    }
    nlohmann::json shares;
    for (int lof = 0; lof <= 5; ++lof) shares[std::to_string(lof)] = area_rated > 0 ? area_at[lof] / area_rated : 0.0;
    const auto optional = [](const std::optional<int>& value) { return value ? nlohmann::json(*value) : nlohmann::json(); };
    summary[niche ? "niche_areas" : "open_hull"] = {{"regions", regions},
                                                    {"regions_rated", rated},
                                                    {"worst_level_of_fouling", optional(worst_lof)},
                                                    {"worst_imo_rating", optional(worst_imo)},
                                                    {"area_rated_m2", area_rated},
                                                    {"level_of_fouling_area_share", shares}};
  }
  return summary;
}

}  // namespace hullmap::cli
