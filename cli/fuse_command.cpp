// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "fusion/dive_fusion.h"
#include "number_checks.h"

namespace hullmap::cli {
namespace {

nlohmann::json summaryJson(const DiveFusionOptions& options, const DiveFusionSummary& summary) {
  nlohmann::json tiles = nlohmann::json::array();
  for (const TileSummary& tile : summary.tiles) {
    tiles.push_back({{"tile", {tile.cell.x(), tile.cell.y(), tile.cell.z()}},
                     {"frames", tile.frames},
                     {"seeds", tile.seeds},
                     {"points_fused", tile.fused},
                     {"points_after_voxels", tile.after_voxels},
                     {"outliers_removed", tile.outliers},
                     {"points_kept", tile.kept},
                     {"seconds", tile.seconds},
                     {"seconds_loading", tile.seconds_loading},
                     {"seconds_fusing", tile.seconds_fusing},
                     {"seconds_filtering", tile.seconds_filtering}});
  }
  return {{"cloud", options.output},
          {"frames", summary.frames},
          {"depth_pixels", summary.depth_pixels},
          {"seeds", summary.counts.seeds},
          {"seeds_in_covered_voxels", summary.counts.covered},
          {"seeds_without_enough_views", summary.counts.too_few_views},
          {"depth_pixels_fused", summary.counts.pixels_fused},
          {"projections_into_other_frames", summary.counts.projections},
          {"projections_on_taken_pixels", summary.counts.taken},
          {"projections_depth_differs", summary.counts.depth_differs},
          {"projections_normal_differs", summary.counts.normal_differs},
          {"points_fused", summary.counts.fused},
          {"points_kept", summary.points},
          {"min_views", options.fusion.min_views},
          {"voxel_m", options.voxel_m},
          {"tile_m", options.tile_m},
          {"tiles", tiles},
          {"seconds", summary.seconds}};
}

}  // namespace

void addFuseCommand(CLI::App& app) {
  auto o = std::make_shared<DiveFusionOptions>();
  auto max_normal_angle_deg = std::make_shared<double>(10.0);
  CLI::App* fuse = app.add_subcommand(
      "fuse",
      "fuses a dive's depth maps into one multi-view consistent point cloud in the world frame: every depth "
      "pixel placed by the exact refractive back projection and its frame's pose, projected into the other "
      "frames by the exact forward projection, kept where at least --min-views frames agree on its depth (1 %) "
      "and normal (10 degrees), merged by confidence and depth variance, one point per --voxel-m cube, "
      "outliers removed, normals turned towards the cameras, colours sampled per channel where each channel's "
      "own projection lands. Tile by tile (--tile-m cubes, side by side on every core, written in order), "
      "so memory holds the frames of the tiles being fused. Writes a binary "
      "PLY (x y z nx ny nz red green blue confidence views; MeshLab and CloudCompare open it) and prints a "
      "JSON summary.\n\n"
      "Example:\n  hullmap fuse demo-dive --depth demo-dive/stereo/depth --poses demo-dive/ground_truth/poses.tum "
      "--out demo-dive/fusion/cloud.ply");
  fuse->add_option("dive", o->dive, "the dive folder")->required()->check(CLI::ExistingDirectory);
  fuse->add_option("--depth", o->depth_folder, "the folder of its depth maps (hullmap stereo's --out)")
      ->required()
      ->check(CLI::ExistingDirectory);
  fuse->add_option("--poses", o->poses, "TUM trajectory: world_from_camera of the left camera at each frame's time")
      ->required();
  fuse->add_option("--out", o->output, "the fused cloud to write (PLY; must not exist)")->required();
  fuse->add_option("--min-views", o->fusion.min_views, "frames that must agree on a point")
      ->capture_default_str()
      ->check(finiteIn(1, 1000));
  fuse->add_option("--voxel-m", o->voxel_m, "side of the cubes whose points are merged into one (0: none)")
      ->capture_default_str()
      ->check(finiteIn(0, 0.1, "m"));
  fuse->add_option("--max-depth-error", o->fusion.max_relative_depth_error,
                   "largest relative depth difference of frames that agree")
      ->capture_default_str()
      ->check(finiteIn(1e-5, 0.5));
  fuse->add_option("--max-normal-angle-deg", *max_normal_angle_deg, "largest normal angle of frames that agree")
      ->capture_default_str()
      ->check(finiteIn(0.1, 90, "degrees"));
  fuse->add_option("--normal-radius-px", o->fusion.normal_radius_px,
                   "a depth pixel's normal is taken from the depth smoothed over this radius, this far on either side")
      ->capture_default_str()
      ->check(finiteIn(1, 64, "px"));
  fuse->add_option("--tile-m", o->tile_m, "side of the cubes the world is fused in, side by side")
      ->capture_default_str()
      ->check(finiteIn(0.05, 100, "m"));
  fuse->callback([o, max_normal_angle_deg] {
    o->fusion.max_normal_angle_rad = *max_normal_angle_deg * M_PI / 180.0;
    const DiveFusionSummary summary = fuseDive(*o);
    std::printf("%s\n", summaryJson(*o, summary).dump(2).c_str());
  });
}

}  // namespace hullmap::cli
