// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "fusion/depth_points.h"
#include "number_checks.h"

namespace hullmap::cli {

void addPointsCommand(CLI::App& app) {
  auto o = std::make_shared<DepthPointsOptions>();
  CLI::App* points = app.add_subcommand(
      "points",
      "writes a dive's depth maps as one point cloud in the world frame without fusing them: every --stride-th "
      "valid pixel in each direction at its exact refractive back projection and depth, placed by its frame's "
      "pose. For tools that know no refraction (a pinhole back projection of these depth maps would misplace "
      "their points). A binary PLY as hullmap fuse writes, whose normals point from each point to its camera "
      "(not surface normals: for turning those a tool estimates); prints a JSON summary.\n\n"
      "Example:\n  hullmap points demo-dive --depth demo-dive/stereo/depth --poses demo-dive/ground_truth/poses.tum "
      "--out demo-dive/fusion/depth_points.ply --stride 2");
  points->add_option("dive", o->dive, "the dive folder")->required()->check(CLI::ExistingDirectory);
  points->add_option("--depth", o->depth_folder, "the folder of its depth maps (hullmap stereo's --out)")
      ->required()
      ->check(CLI::ExistingDirectory);
  points->add_option("--poses", o->poses, "TUM trajectory: world_from_camera of the left camera at each frame's time")
      ->required();
  points->add_option("--out", o->output, "the cloud to write (PLY; must not exist)")->required();
  points->add_option("--stride", o->stride, "every this many pixels in each direction")
      ->capture_default_str()
      ->check(finiteIn(1, 64));
  points->callback([o] {
    const DepthPointsSummary summary = writeDepthPoints(*o);
    const nlohmann::json report = {{"cloud", o->output},
                                   {"frames", summary.frames},
                                   {"stride", o->stride},
                                   {"points", summary.points},
                                   {"seconds", summary.seconds}};
    std::printf("%s\n", report.dump(2).c_str());
  });
}

}  // namespace hullmap::cli
