// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "coverage/dive_coverage.h"
#include "number_checks.h"

namespace hullmap::cli {

void addCoverageCommand(CLI::App& app) {
  auto o = std::make_shared<DiveCoverageOptions>();
  auto gsd_mm = std::make_shared<double>(0.5);
  auto max_angle_deg = std::make_shared<double>(60);
  CLI::App* coverage = app.add_subcommand(
      "coverage",
      "says what a dive saw of the hull's mesh, and how well: for every face, the views (both cameras of every "
      "frame) that see it whole, by ray casting through the exact refractive model as the texturing stage does; "
      "its finest ground sample distance (the side of one pixel's footprint on the face, from the face's area "
      "in the image), its squarest viewing angle (to the water ray that sees it), the distance and the time it "
      "was first seen. Then the area seen by one, two and three views or more, and seen well (a view at most "
      "--gsd-mm and --max-angle-deg); the same per region of the hull (1 m squares and niche areas, along the "
      "ship and down from the waterline where --hull gives the hull in the poses' frame, otherwise in the mesh's "
      "own unrolled coordinates); and the gaps, the connected parts of the surveyed area not seen or not seen "
      "well, largest first, each with its area and place. With --cloud, each region's macrofouling cover estimated "
      "from the colour of the fused cloud's points (those tinted beyond what slime gives, or off the paint's colour "
      "and brighter than it), and the Level of Fouling it suggests (marked partly seen where less than half the region was). "
      "Writes OUT/coverage.json (README, \"Coverage\"), "
      "coverage_map.png (the unrolled hull: views, GSD, gaps outlined and numbered), gsd_histogram.png and "
      "coverage_over_time.png, and prints the JSON's main figures.\n\n"
      "Example:\n  hullmap coverage demo-dive --poses demo-dive/ground_truth/poses.tum --mesh demo-dive/mesh/mesh.ply "
      "--hull demo-dive/ground_truth/hull.json --cloud demo-dive/fusion/cloud.ply --out demo-dive/coverage");
  coverage->add_option("dive", o->dive, "the dive folder")->required()->check(CLI::ExistingDirectory);
  coverage->add_option("--poses", o->poses, "TUM trajectory: world_from_camera of the left camera at each frame's time")
      ->required();
  coverage->add_option("--mesh", o->mesh, "the hull's mesh in the poses' world frame (PLY, hullmap mesh's --out)")
      ->required();
  coverage->add_option("--out", o->output, "the folder to write (must not exist)")->required();
  coverage->add_option("--hull", o->hull,
                       "the hull in the poses' world frame (x along the ship, z up, waterline at z = 0): a "
                       "hullmap-hull/1 file or the simulator's ground_truth/hull.json (README, \"Coverage\"); "
                       "without it, regions and gaps are placed in the mesh's unrolled coordinates");
  coverage->add_option("--cloud", o->cloud,
                       "the fused cloud (hullmap fuse's --out): each region's macrofouling cover estimated from its "
                       "points' colour, and the Level of Fouling it suggests");
  coverage->add_option("--fouling-colour-distance", o->fouling.colour_distance,
                       "a point of the cloud may be fouled where its chromaticity (r, g) / (r + g + b) lies further "
                       "than this from the paint's, the cloud's commonest: it is, where it is also brighter than the "
                       "paint by --fouling-brighter-than-paint (shells)")
      ->capture_default_str()
      ->check(finiteIn(0.001, 1));
  coverage->add_option("--fouling-organism-tint", o->fouling.organism_tint,
                       "a point of the cloud is fouled where its chromaticity lies further than this from the "
                       "paint's, whatever its brightness: further than a slime film or rust tints the paint (algae)")
      ->capture_default_str()
      ->check(finiteIn(0.001, 1));
  coverage->add_option("--fouling-brighter-than-paint", o->fouling.brighter_than_paint,
                       "shells and tubes: a point off the paint's colour is fouled where it is brighter than the "
                       "paint's median by this factor (slime, primer and rust are not)")
      ->capture_default_str()
      ->check(finiteIn(0.1, 100));
  coverage->add_option("--gsd-mm", *gsd_mm,
                       "seen well: a ground sample distance of at most this, mm per pixel (0.5 makes out "
                       "organisms of a few millimetres)")
      ->capture_default_str()
      ->check(finitePositive(100, "mm"));
  coverage->add_option("--max-angle-deg", *max_angle_deg,
                       "seen well: at most this angle between the face's normal and the view, degrees")
      ->capture_default_str()
      ->check(finiteIn(0, 90, "degrees"));
  coverage->add_option("--cell-mm", o->cell_m, "the unrolled map's cell, mm (coarser where the map would pass 16 M cells)")
      ->default_str("10")
      ->transform([](std::string text) {
        const double mm = std::stod(text);
        if (!(mm >= 1 && mm <= 1000)) throw CLI::ValidationError("--cell-mm", "must lie in [1, 1000] mm");
        return std::to_string(mm / 1000);
      });
  coverage->callback([o, gsd_mm, max_angle_deg] {
    o->thresholds.gsd_m = *gsd_mm / 1000;
    o->thresholds.max_angle_rad = *max_angle_deg * M_PI / 180;
    const nlohmann::json report = coverDive(*o);
    nlohmann::json shown;
    for (const char* key : {"area_m2", "area_seen_m2", "area_seen_2_views_m2", "area_seen_3_views_m2", "area_at_gsd_m2",
                            "fraction_seen", "fraction_at_gsd", "gsd_mm_median", "gsd_mm_p95", "angle_deg_median",
                            "views_median", "gaps_count", "gaps_area_m2", "gaps_at_gsd_count", "gaps_at_gsd_area_m2",
                            "surface_frame", "seconds"}) {
      shown[key] = report.at(key);
    }
    shown["regions"] = report.at("regions").size();
    shown["coverage"] = o->output + "/coverage.json";
    std::printf("%s\n", shown.dump(2).c_str());
  });
}

}  // namespace hullmap::cli
