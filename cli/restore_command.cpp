// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <memory>

#include "commands.h"
#include "restoration/dive_restoration.h"

namespace hullmap::cli {

void addRestoreCommand(CLI::App& app) {
  auto o = std::make_shared<DiveRestorationOptions>();
  CLI::App* restore = app.add_subcommand(
      "restore",
      "restores a dive's images with the surface of its mesh: each pixel's green ray in water (exact refractive "
      "back projection) is cast against the mesh, then (1) chromatic aberration removed: red and blue resampled "
      "where their own exact projections of that surface point land, the raw geometry kept; (2) distortion "
      "removed: the image a pinhole in water at the camera's paraxial viewpoint would have taken, each channel "
      "sampled through its own exact projection, so that straight welds are straight at every distance. Both "
      "cameras of each frame. Writes OUT/corrected/{left,right}/FRAME.png, OUT/pinhole/{left,right}/FRAME.png "
      "(RGBA, transparent where no surface is seen) with FRAME.json beside each (the pinhole's fx fy cx cy and "
      "world pose), and OUT/restore.json (with, on a simulated dive, the channels' misalignment before and after "
      "against the true depth).\n\n"
      "Example:\n  hullmap restore demo-dive --poses demo-dive/ground_truth/poses.tum --mesh demo-dive/mesh/mesh.ply "
      "--out demo-dive/restored --frames 0,10,20-22");
  restore->add_option("dive", o->dive, "the dive folder")->required()->check(CLI::ExistingDirectory);
  restore->add_option("--poses", o->poses, "TUM trajectory: world_from_camera of the left camera at each frame's time")
      ->required();
  restore->add_option("--mesh", o->mesh, "the hull's mesh in the world frame (PLY, hullmap mesh's --out)")->required();
  restore->add_option("--out", o->output, "the folder to write (must not exist)")->required();
  restore->add_option("--frames", o->frames, "the frames to restore: all, or numbers and ranges (0,5,10-20)")
      ->capture_default_str();
  restore->callback([o] {
    const DiveRestorationSummary summary = restoreDive(*o);
    std::printf("restored %zu frames into %s in %.1f s: %ld of %ld raw pixels corrected; red misalignment "
                "median %.3f px (raw %.3f), blue %.3f px (raw %.3f) against the true depth%s\n",
                summary.frames, o->output.c_str(), summary.seconds, summary.pixels_corrected, summary.pixels,
                summary.red_after.median_px, summary.red_before.median_px, summary.blue_after.median_px,
                summary.blue_before.median_px, summary.red_after.pixels > 0 ? "" : " (none: not a simulated dive)");
  });
}

}  // namespace hullmap::cli
