// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "hull_meshing.h"
#include "number_checks.h"

namespace hullmap::cli {

void addMeshCommand(CLI::App& app) {
  auto o = std::make_shared<HullMeshingOptions>();
  CLI::App* mesh = app.add_subcommand(
      "mesh",
      "meshes a fused cloud: its points averaged in --spacing-m cubes, then tile by tile (--tile-m cubes, each with the points within --tile-overlap-m round it; the pieces "
      "share the points along their seams), by --method: advancing-front (the points jet-smoothed, then CGAL's advancing "
      "front reconstruction, which interpolates them and keeps the boundaries of what was seen) or scale-space (CGAL's "
      "scale-space reconstruction: an alpha shape of the points smoothed at a coarse scale, interpolating the points). "
      "Then OpenMesh cleanup: faces that would break manifoldness refused, "
      "degenerate faces and small pieces removed, holes up to --fill-holes-m filled, decimation by quadric error "
      "up to --max-error-m. Writes a binary PLY in the world frame with per-vertex colour and normal and per-face "
      "views (MeshLab and CloudCompare open it) and prints a JSON summary.\n\n"
      "Example:\n  hullmap mesh demo-dive/fusion/cloud.ply --out demo-dive/mesh/mesh.ply");
  mesh->add_option("cloud", o->cloud, "the fused cloud (PLY, hullmap fuse's --out)")->required()->check(CLI::ExistingFile);
  mesh->add_option("--out", o->output, "the mesh to write (PLY; must not exist)")->required();
  const std::map<std::string, ReconstructionMethod> methods = {
      {methodName(ReconstructionMethod::AdvancingFront), ReconstructionMethod::AdvancingFront},
      {methodName(ReconstructionMethod::ScaleSpace), ReconstructionMethod::ScaleSpace}};
  mesh->add_option("--method", o->reconstruction.method, "the surface reconstruction")
      ->transform(CLI::CheckedTransformer(methods, CLI::ignore_case))
      ->default_str(methodName(o->reconstruction.method));
  mesh->add_option("--spacing-m", o->spacing_m,
                   "the points in each cube of this side averaged into one before meshing: interpolating methods "
                   "need points noisier by less than their spacing (0: as they are)")
      ->capture_default_str()
      ->check(finiteIn(0, 0.1, "m"));
  mesh->add_option("--tile-m", o->tiling.tile_m, "the side of the cubes meshed one at a time")
      ->capture_default_str()
      ->check(finiteIn(0.01, 100, "m"));
  mesh->add_option("--tile-overlap-m", o->tiling.overlap_m, "the points round a cube meshed with it")
      ->capture_default_str()
      ->check(finiteIn(0, 1, "m"));
  mesh->add_option("--smooth-neighbours", o->reconstruction.smooth_neighbours,
                   "advancing front: each point moved onto the quadric of this many nearest first (0: none)")
      ->capture_default_str()
      ->check(finiteIn(0, 10000));
  mesh->add_option("--smooth-max-residual-m", o->reconstruction.smooth_max_residual_m,
                   "advancing front: a point whose quadric leaves its neighbours further off (rms) is fitted to its "
                   "nearest half instead, and so on (0: never)")
      ->capture_default_str()
      ->check(finiteIn(0, 0.1, "m"));
  mesh->add_option("--max-perimeter-m", o->reconstruction.advancing_front.max_perimeter_m,
                   "advancing front: no triangle with a longer perimeter; gaps wider than about a third of it stay "
                   "open (0: no bound)")
      ->capture_default_str()
      ->check(finiteIn(0, 10, "m"));
  mesh->add_option("--scale-space-iterations", o->reconstruction.scale_space.iterations,
                   "scale space: smoothing steps before the alpha shape")
      ->capture_default_str()
      ->check(finiteIn(0, 100));

  mesh->add_option("--fill-holes-m", o->cleanup.fill_holes_m, "holes spanning at most this are filled (0: none)")
      ->capture_default_str()
      ->check(finiteIn(0, 10, "m"));
  mesh->add_option("--max-error-m", o->cleanup.max_error_m,
                   "the decimation moves the surface by at most about this (0: no decimation)")
      ->capture_default_str()
      ->check(finiteIn(0, 0.1, "m"));
  mesh->callback([o] {
    const HullMeshingSummary s = meshCloud(*o);
    const nlohmann::json report = {{"mesh", o->output},
                                   {"method", methodName(o->reconstruction.method)},
                                   {"points", s.points},
                                   {"points_thinned", s.points_thinned},
                                   {"tiles", s.tiles},
                                   {"tiles_without_surface", s.tiles_without_surface},
                                   {"seconds_slowest_tile", s.seconds_slowest_tile},
                                   {"faces_reconstructed", s.faces_reconstructed},
                                   {"faces_not_manifold", s.cleanup.faces_not_manifold},
                                   {"faces_degenerate", s.cleanup.faces_degenerate},
                                   {"components_removed", s.cleanup.components_removed},
                                   {"holes_filled", s.cleanup.holes_filled},
                                   {"vertices", s.vertices},
                                   {"faces", s.faces},
                                   {"area_m2", s.area_m2},
                                   {"seconds_reconstruction", s.seconds_reconstruction},
                                   {"seconds_cleanup", s.seconds_cleanup},
                                   {"seconds", s.seconds}};
    std::printf("%s\n", report.dump(2).c_str());
  });
}

}  // namespace hullmap::cli
