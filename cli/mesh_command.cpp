// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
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
      "meshes a fused cloud: the points smoothed (CGAL's jet smoothing), CGAL's advancing front reconstruction (it interpolates the points and keeps the "
      "boundaries of what was seen), then OpenMesh cleanup: faces that would break manifoldness refused, "
      "degenerate faces and small pieces removed, holes up to --fill-holes-m filled, decimation by quadric error "
      "up to --max-error-m. Writes a binary PLY in the world frame with per-vertex colour and normal and per-face "
      "views (MeshLab and CloudCompare open it) and prints a JSON summary.\n\n"
      "Example:\n  hullmap mesh demo-dive/fusion/cloud.ply --out demo-dive/mesh/mesh.ply");
  mesh->add_option("cloud", o->cloud, "the fused cloud (PLY, hullmap fuse's --out)")->required()->check(CLI::ExistingFile);
  mesh->add_option("--out", o->output, "the mesh to write (PLY; must not exist)")->required();
  mesh->add_option("--smooth-neighbours", o->smooth_neighbours,
                   "each point moved onto the quadric of this many nearest before meshing (0: none)")
      ->capture_default_str()
      ->check(finiteIn(0, 1000));
  mesh->add_option("--max-perimeter-m", o->advancing_front.max_perimeter_m,
                   "no triangle with a longer perimeter: gaps wider than about a third of it stay open (0: no bound)")
      ->capture_default_str()
      ->check(finiteIn(0, 10, "m"));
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
                                   {"points", s.points},
                                   {"faces_reconstructed", s.faces_reconstructed},
                                   {"faces_not_manifold", s.cleanup.faces_not_manifold},
                                   {"faces_degenerate", s.cleanup.faces_degenerate},
                                   {"components_removed", s.cleanup.components_removed},
                                   {"holes_filled", s.cleanup.holes_filled},
                                   {"vertices", s.vertices},
                                   {"faces", s.faces},
                                   {"area_m2", s.area_m2},
                                   {"seconds_smoothing", s.seconds_smoothing},
                                   {"seconds_reconstruction", s.seconds_reconstruction},
                                   {"seconds_cleanup", s.seconds_cleanup},
                                   {"seconds", s.seconds}};
    std::printf("%s\n", report.dump(2).c_str());
  });
}

}  // namespace hullmap::cli
