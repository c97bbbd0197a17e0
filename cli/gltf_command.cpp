// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/output_check.h"
#include "dataset/loaded_dive.h"
#include "dataset/triangle_mesh.h"
#include "gltf/glb_export.h"

namespace hullmap::cli {
namespace {

struct GltfOptions {
  std::string mesh, output, dive;
};

}  // namespace

void addGltfCommand(CLI::App& app) {
  auto o = std::make_shared<GltfOptions>();
  CLI::App* gltf = app.add_subcommand(
      "gltf",
      "writes a mesh as one self-contained glTF 2.0 binary (.glb) that any glTF viewer opens (a browser's, "
      "Blender, MeshLab) and the Khronos glTF-Validator passes with nothing to report: the mesh's vertex "
      "colours (the fused cloud's, sampled per channel without the port's chromatic aberration) shown unlit, "
      "positions in a local frame whose offset is the node's translation, the dive's description in "
      "asset.extras. For a model textured from the dive's images: hullmap texture.\n\n"
      "Example:\n  hullmap gltf demo-dive/mesh/mesh.ply --out demo-dive/mesh/model.glb --dive demo-dive");
  gltf->add_option("mesh", o->mesh, "the mesh (PLY, hullmap mesh's --out)")->required();
  gltf->add_option("--out", o->output, "the model to write (.glb; must not exist)")->required();
  gltf->add_option("--dive", o->dive, "the dive the mesh is of: its description goes into the model")
      ->check(CLI::ExistingDirectory);
  gltf->callback([o] {
    checkNewFile(o->output);
    nlohmann::json extras = {{"software", "hullmap 0.1.0"},
                             {"mesh", o->mesh},
                             {"frame", "world frame, metres; the node's translation is the local origin's offset"},
                             {"colour", "per vertex, from the fused cloud"}};
    if (!o->dive.empty()) extras["dive"] = diveDescription(loadDive(o->dive));
    const TriangleMesh mesh = readTriangleMesh(o->mesh);
    writeGlb(o->output, mesh, extras);
    std::printf("wrote %s: %zu vertices, %zu faces%s\n", o->output.c_str(), mesh.positions.size(), mesh.faces.size(),
                mesh.colours.empty() ? " (the mesh has no colours: the model is white)" : "");
  });
}

}  // namespace hullmap::cli
