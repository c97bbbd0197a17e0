// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_field.h"
#include "coverage/hull_description.h"
#include "coverage/surface_frame.h"
#include "coverage/true_coverage.h"
#include "dataset/frame_poses.h"
#include "dataset/image_file.h"
#include "dataset/loaded_dive.h"
#include "dataset/triangle_mesh.h"

namespace hullmap::cli {
namespace {

struct EvalCoverageOptions {
  std::string dive, coverage;
  long samples = 200000;
};

// The coverage report's figure `key`, a number; InputError naming the file otherwise.
double reportedNumber(const nlohmann::json& report, const std::string& key, const std::string& path) {
  return JsonField(report, "", path).required(key).number();
}

nlohmann::json evaluateCoverage(const EvalCoverageOptions& options) {
  namespace fs = std::filesystem;
  const fs::path truth = fs::path(options.dive) / "ground_truth";
  for (const char* file : {"hull_mesh.ply", "poses.tum", "hull.json", "depth"}) {
    if (!fs::exists(truth / file)) throw InputError((truth / file).string() + ": missing (not a simulated dive?)");
  }
  const nlohmann::json report = parseJsonStrictly(readFile(options.coverage), options.coverage);
  const double estimated = reportedNumber(report, "area_seen_m2", options.coverage);
  const double estimated_twice = reportedNumber(report, "area_seen_2_views_m2", options.coverage);
  const LoadedDive loaded = loadDive(options.dive);
  const std::vector<RigidTransform> poses = framePoses(loaded, (truth / "poses.tum").string());
  const TriangleMesh surface = readTriangleMesh((truth / "hull_mesh.ply").string());
  const auto percent = [](double estimate, double truth_value) {
    return truth_value > 0 ? 100 * (estimate - truth_value) / truth_value : 0.0;
  };
  const SurfaceFrame frame = SurfaceFrame::ofHull(readHullDescription((truth / "hull.json").string()));
  const TrueCoverage seen = trueCoverage(surface, unrolledFaceAreas(surface, frame.locate(surface)),
                                         frameViews(loaded, poses), (truth / "depth").string(), options.samples);

  // Per region of the hull, and within the mesh's own surface, where the
  // report is in the hull's frame.
  nlohmann::json regions = nlohmann::json::array(), within_mesh;
  if (report.value("surface_frame", "") == "hull") {
    const JsonField map(report.at("map"), "map", options.coverage);
    const double cell_m = map.required("cell_m").positive();
    const Eigen::Vector2d low(map.required("x_m").numbers(2)[0], map.required("s_m").numbers(2)[0]);
    const fs::path cells_path = fs::path(options.coverage).parent_path() / "coverage_cells.png";
    const cv::Mat cells = readImageFileOrThrow(cells_path.string());
    if (cells.type() != CV_8UC1) throw InputError(cells_path.string() + ": not the coverage's 8-bit grey cell map");
    std::map<int, long> seen_in_region;
    long seen_on_mesh = 0;
    for (size_t i = 0; i < seen.points.size(); ++i) {
      if (seen.views_of_point[i] == 0) continue;
      const Eigen::Vector2d surface = frame.locate(seen.points[i].cast<double>());
      ++seen_in_region[frame.regionAt(surface)];
      const Eigen::Vector2d cell = (surface - low) / cell_m;
      const int column = static_cast<int>(std::floor(cell.x())), row = static_cast<int>(std::floor(cell.y()));
      seen_on_mesh += row >= 0 && column >= 0 && row < cells.rows && column < cells.cols && cells.at<uchar>(row, column) > 0;
    }
    // What the views truly saw of the part of the hull that the mesh covers
    // (the cells of its unrolled map that hold surface): the figure the
    // report's own area seen is to match, since it cannot know of surface
    // beyond its mesh.
    const double true_on_mesh = seen.area_m2 * seen_on_mesh / static_cast<double>(seen.samples);
    within_mesh = {{"true_area_seen_m2", true_on_mesh},
                   {"area_seen_difference_percent", percent(estimated, true_on_mesh)},
                   {"share_of_true_area_seen", seen.area_seen_m2 > 0 ? true_on_mesh / seen.area_seen_m2 : 0.0}};
    for (const nlohmann::json& region : report.at("regions")) {
      const int id = region.at("region").get<int>();
      const double true_area = seen.area_m2 * seen_in_region[id] / static_cast<double>(seen.samples);
      regions.push_back({{"region", id},
                         {"name", frame.regionName(id)},
                         {"area_seen_m2", region.at("area_seen_m2")},
                         {"true_area_seen_m2", true_area}});
    }
  }
  // The suggested Levels of Fouling against the simulator's, where the
  // report has them (hullmap coverage --cloud) in the hull's frame.
  nlohmann::json fouling;
  if (report.value("surface_frame", "") == "hull" && fs::exists(truth / "regions.json")) {
    const nlohmann::json truth_regions =
        parseJsonStrictly(readFile((truth / "regions.json").string()), (truth / "regions.json").string()).at("regions");
    std::map<int, const nlohmann::json*> true_region;
    for (const nlohmann::json& region : truth_regions) true_region[region.at("region").get<int>()] = &region;
    // Over every region suggested, and over those seen at least half
    // (coverage/fouling_estimate.h): a sliver's estimate is of the sliver.
    struct Agreement {
      int regions = 0, exact = 0, within_one = 0;
      void add(int suggested, int true_level) {
        ++regions;
        exact += suggested == true_level;
        within_one += std::abs(suggested - true_level) <= 1;
      }
      nlohmann::json fraction(int count) const {
        return regions > 0 ? nlohmann::json(static_cast<double>(count) / regions) : nlohmann::json();
      }
    };
    nlohmann::json per_region = nlohmann::json::array();
    Agreement all, seen_at_least_half;
    for (const nlohmann::json& region : report.at("regions")) {
      const auto found = true_region.find(region.at("region").get<int>());
      if (!region.contains("suggested_level_of_fouling") || found == true_region.end()) continue;
      const int suggested = region.at("suggested_level_of_fouling").get<int>();
      const int true_level = found->second->at("level_of_fouling").get<int>();
      const bool partly_seen = region.value("partly_seen", false);
      all.add(suggested, true_level);
      if (!partly_seen) seen_at_least_half.add(suggested, true_level);
      per_region.push_back({{"region", region.at("region")},
                            {"name", region.at("name")},
                            {"suggested_level_of_fouling", suggested},
                            {"true_level_of_fouling", true_level},
                            {"partly_seen", partly_seen},
                            {"region_fraction_seen", region.value("region_fraction_seen", nlohmann::json())},
                            {"macrofouling_cover_percent_estimate", region.at("macrofouling_cover_percent_estimate")},
                            {"true_macrofouling_cover_percent", found->second->at("macrofouling_cover_percent")}});
    }
    if (all.regions > 0) {
      fouling = {{"regions", all.regions},
                 {"exact", all.exact},
                 {"within_one_rank", all.within_one},
                 {"exact_fraction", all.fraction(all.exact)},
                 {"within_one_rank_fraction", all.fraction(all.within_one)},
                 {"regions_seen_at_least_half", seen_at_least_half.regions},
                 {"exact_fraction_seen_at_least_half", seen_at_least_half.fraction(seen_at_least_half.exact)},
                 {"within_one_rank_fraction_seen_at_least_half",
                  seen_at_least_half.fraction(seen_at_least_half.within_one)},
                 {"per_region", per_region}};
    }
  }
  return {{"coverage", options.coverage},
          {"fouling", fouling},
          {"samples", seen.samples},
          {"true_surface_area_m2", seen.area_m2},
          {"true_area_seen_m2", seen.area_seen_m2},
          {"true_area_seen_standard_error_m2", seen.area_seen_standard_error_m2},
          {"true_area_seen_2_views_m2", seen.area_seen_2_views_m2},
          {"area_seen_m2", estimated},
          {"area_seen_2_views_m2", estimated_twice},
          {"area_seen_difference_percent", percent(estimated, seen.area_seen_m2)},
          {"area_seen_2_views_difference_percent", percent(estimated_twice, seen.area_seen_2_views_m2)},
          {"within_mesh", within_mesh},
          {"area_imaged_m2", report.contains("area_imaged_m2") ? report.at("area_imaged_m2") : nlohmann::json()},
          {"area_imaged_difference_percent",
           report.contains("area_imaged_m2") ? nlohmann::json(percent(report.at("area_imaged_m2").get<double>(), seen.area_seen_m2))
                                             : nlohmann::json()},
          {"regions", regions}};
}

}  // namespace

void addEvalCoverageCommand(CLI::App& eval) {
  auto o = std::make_shared<EvalCoverageOptions>();
  CLI::App* command = eval.add_subcommand(
      "coverage",
      "compares a coverage report (hullmap coverage's coverage.json) with what a simulated dive truly saw: "
      "--samples points drawn uniformly over the simulator's ground-truth surface (ground_truth/hull_mesh.ply), "
      "each seen by a view where it projects into the image through the exact model and the view's true depth map "
      "holds its depth (ground_truth/depth, left and right); the true area seen by one view or more and by two, "
      "with the sampling's standard error, beside the report's, in total and per region where the report is in "
      "the hull's frame. Prints JSON.\n\n"
      "Example:\n  hullmap eval coverage demo-dive --coverage demo-dive/coverage/coverage.json");
  command->add_option("dive", o->dive, "the simulated dive folder")->required()->check(CLI::ExistingDirectory);
  command->add_option("--coverage", o->coverage, "the report to judge (coverage.json)")->required()->check(CLI::ExistingFile);
  command->add_option("--samples", o->samples, "points drawn over the true surface")
      ->capture_default_str()
      ->check(CLI::Range(1000L, 100000000L));
  command->callback([o] { std::printf("%s\n", evaluateCoverage(*o).dump(2).c_str()); });
}

}  // namespace hullmap::cli
