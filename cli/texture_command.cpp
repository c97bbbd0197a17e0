// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "dive_texturing.h"
#include "number_checks.h"

namespace hullmap::cli {
namespace {

// A simulated dive's true attenuation per channel (its
// ground_truth/light.json); null where the dive has none.
nlohmann::json trueAttenuation(const std::string& dive) {
  const std::filesystem::path truth = std::filesystem::path(dive) / "ground_truth" / "light.json";
  if (!std::filesystem::exists(truth)) return nullptr;
  try {
    return nlohmann::json::parse(readFile(truth.string())).at("direct_attenuation_per_m");
  } catch (const nlohmann::json::exception& error) {
    throw InputError(truth.string() + ": not the simulator's light file (" + error.what() + ")");
  }
}

// The fitted lighting, and beside it the true attenuation where known.
nlohmann::json lightingJson(const LightingFit& fit, const nlohmann::json& true_attenuation) {
  nlohmann::json json = fit.model.toJson();
  if (!true_attenuation.is_null()) json["true_attenuation_per_m"] = true_attenuation;
  json["observations"] = fit.observations;
  json["outliers"] = fit.outliers;
  json["faces_seen_twice"] = fit.faces;
  const auto per_channel = [](const auto& bgr) {
    return nlohmann::json{{"blue", bgr[0]}, {"green", bgr[1]}, {"red", bgr[2]}};
  };
  json["residual_rms_log"] = per_channel(fit.residual_rms);
  json["attenuation_standard_error_per_m"] = per_channel(fit.attenuation_standard_error_per_m);
  json["independent_distance_spread_m"] = per_channel(fit.independent_distance_spread_m);
  json["attenuation_identified"] = per_channel(fit.attenuation_identified);
  return json;
}

}  // namespace

void addTextureCommand(CLI::App& app) {
  auto o = std::make_shared<DiveTexturingOptions>();
  auto attenuation = std::make_shared<std::string>("keep");
  CLI::App* texture = app.add_subcommand(
      "texture",
      "textures a dive's mesh from its images and writes the hull model as one self-contained glTF binary "
      "(.glb): which faces each camera of each frame sees whole (four points of each face, each ray cast "
      "against the mesh through the exact refractive model); each face's view chosen as a Markov random field "
      "(a face prefers the view in which it is largest, i.e. the finest ground sample distance at the squarest "
      "angle, among the views whose colour of it agrees with the others' once the fitted lighting is "
      "allowed for; a seam between faces of two views costs --smoothness; alpha expansion with Boykov-Kolmogorov "
      "max-flow); with --attenuation compensate, the lighting fitted to the faces' brightness in their views and "
      "divided out of every texel; faces of one view that share edges as one chart, charts packed onto pages of at most "
      "--max-texture-px, every texel sampled per colour channel where that channel's own exact projection "
      "lands (no chromatic aberration in the texture); then global seam levelling (one colour offset per chart "
      "vertex and channel, by conjugate gradients) and local seam levelling (Poisson editing on a 20-texel strip "
      "along each seam). Faces no view sees keep the mesh's vertex colours. Prints a "
      "JSON summary. --exclude-frames keeps frames apart for eval texture.\n\n"
      "Example:\n  hullmap texture demo-dive --mesh demo-dive/mesh/mesh.ply --poses demo-dive/ground_truth/poses.tum "
      "--out demo-dive/texture/model.glb");
  texture->add_option("dive", o->dive, "the dive folder")->required()->check(CLI::ExistingDirectory);
  texture->add_option("--mesh", o->mesh, "the hull's mesh in the world frame (PLY, hullmap mesh's --out)")->required();
  texture->add_option("--poses", o->poses, "TUM trajectory: world_from_camera of the left camera at each frame's time")
      ->required();
  texture->add_option("--out", o->output, "the model to write (.glb; must not exist)")->required();
  texture->add_option("--exclude-frames", o->exclude_frames,
                      "frames not to texture from, kept apart for eval texture (numbers and ranges: 5,25,40-42)");
  texture->add_option("--max-texture-px", o->atlas.max_page_px,
                      "the largest width and height of a texture page: 1024, 2048, 4096 or 8192 (a power of two, "
                      "as viewers mipmap it)")
      ->capture_default_str()
      ->check(CLI::IsMember({1024, 2048, 4096, 8192}));
  texture->add_option("--smoothness", o->selection.smoothness,
                      "the view selection's Potts weight: what a seam between two faces costs, against 1 for "
                      "a face's coarsest view over its finest (0: every face from its largest view)")
      ->capture_default_str()
      ->check(finiteIn(0, 100));
  texture->add_option("--attenuation", *attenuation,
                      "compensate: fit how the lights, the lens and the water make a point brighter or darker "
                      "with its distance and its place in the image (per channel: attenuation beta, 1/r^2, "
                      "Lambertian incidence, a flat field per camera) to the many views of each face, and "
                      "texture with it divided out, as if every point were seen on the axis at the median "
                      "distance; keep: the colours as the images show them")
      ->check(CLI::IsMember({"keep", "compensate"}))
      ->capture_default_str();
  texture->add_option("--seam-levelling", o->level_seams,
                      "global seam levelling: one colour offset per chart vertex and channel, so that charts meet "
                      "their neighbours' colours at their seams (true or false)")
      ->capture_default_str();
  texture->add_option("--local-seam-levelling", o->level_seams_locally,
                      "local seam levelling: what is left of each seam's step spread over a strip of 20 texels "
                      "along it by Poisson editing (true or false)")
      ->capture_default_str();
  texture->callback([o, attenuation] {
    o->compensate_lighting = *attenuation == "compensate";
    // Read before any work, so that a bad file stops the run before the model is written.
    const nlohmann::json true_attenuation = trueAttenuation(o->dive);
    const DiveTexturingSummary summary = textureDive(*o);
    const LightingFit& lighting = summary.lighting;
    if (o->compensate_lighting && lighting.observations > 0 && !lighting.attenuation_identified[1]) {
      std::fprintf(stderr,
                   "texture: warning: the attenuation is not identified: the views see each face from nearly one "
                   "distance (a spread of %.1f mm beyond what its place in the image explains; %.0f mm are needed), "
                   "so beta cannot be told from the flat field. Together they describe the brightness at the "
                   "distances flown, where the compensated texture holds, but beta is not the water's.\n",
                   1000 * lighting.independent_distance_spread_m[1], 1000 * kIdentifyingDistanceSpread);
    }
    nlohmann::json pages = nlohmann::json::array();
    for (const auto& [width, height] : summary.pages) pages.push_back({width, height});
    const nlohmann::json report = {{"model", o->output},
                                   {"excluded_frames", summary.excluded_frames},
                                   {"views", summary.views},
                                   {"faces", summary.faces},
                                   {"faces_textured", summary.faces_textured},
                                   {"faces_unseen", summary.faces - summary.faces_textured},
                                   {"face_views_seen", summary.face_views},
                                   {"charts", summary.charts},
                                   {"view_selection",
                                    {{"energy_largest_views", summary.selection.initial_energy},
                                     {"energy", summary.selection.energy},
                                     {"cycles", summary.selection.cycles},
                                     {"expansions", summary.selection.expansions}}},
                                   {"pages", pages},
                                   {"texels", summary.texels},
                                   {"seconds_visibility", summary.seconds_visibility},
                                   {"seconds_atlas", summary.seconds_atlas},
                                   {"lighting", lightingJson(summary.lighting, true_attenuation)},
                                   {"views_disagreeing", summary.lighting.disagreeing.size()},
                                   {"seconds_lighting", summary.seconds_lighting},
                                   {"seconds_selection", summary.seconds_selection},
                                   {"seam_levelling",
                                    {{"unknowns", summary.levelling.unknowns},
                                     {"seam_vertices", summary.levelling.seam_vertices},
                                     {"iterations", summary.levelling.iterations},
                                     {"converged", summary.levelling.converged},
                                     {"mean_offset", summary.levelling.mean_offset}}},
                                   {"seconds_levelling", summary.seconds_levelling},
                                   {"local_seam_levelling",
                                    {{"seam_texels", summary.local_levelling.seam_texels},
                                     {"strip_texels", summary.local_levelling.strip_texels},
                                     {"mean_change", summary.local_levelling.mean_change}}},
                                   {"seconds_local_levelling", summary.seconds_local_levelling},
                                   {"seconds_writing", summary.seconds_writing},
                                   {"seconds", summary.seconds}};
    std::printf("%s\n", report.dump(2).c_str());
  });
}

}  // namespace hullmap::cli
