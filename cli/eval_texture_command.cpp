// SPDX-License-Identifier: GPL-3.0-or-later
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "evaluation/texture_evaluation.h"

namespace hullmap::cli {
namespace {

nlohmann::json scoresJson(const TextureScores& scores) {
  return {{"psnr_db", scores.psnr_db},
          {"ssim", scores.ssim},
          {"seam_step", scores.steps.seam_step},
          {"interior_step", scores.steps.interior_step},
          {"seam_samples", scores.steps.seam_samples},
          {"interior_pairs", scores.steps.interior_pairs}};
}

}  // namespace

void addEvalTextureCommand(CLI::App& eval) {
  auto o = std::make_shared<TextureEvaluationOptions>();
  CLI::App* texture = eval.add_subcommand(
      "texture",
      "a textured model against frames it was not textured from (hullmap texture --exclude-frames): the model "
      "rendered into both cameras of each frame through the exact refractive model and compared with the "
      "frame's image freed of chromatic aberration by the model's surface. Side by side, in the same run: a "
      "baseline textured from the same mesh and views, each face from its nearest view, with no seam "
      "levelling. Prints JSON: psnr_db and ssim over the pixels both cover, seam_step (the mean colour step "
      "across seams, grey levels) and interior_step (between neighbouring texels inside charts), and the same "
      "under \"baseline\".\n\n"
      "Example:\n  hullmap texture demo-dive --mesh demo-dive/mesh/mesh.ply --poses demo-dive/ground_truth/poses.tum "
      "--exclude-frames 5,25,45,65,85,105,125 --out held-out.glb\n"
      "  hullmap eval texture --model held-out.glb --dive demo-dive --poses demo-dive/ground_truth/poses.tum "
      "--frames 5,25,45,65,85,105,125");
  texture->add_option("--model", o->model, "the textured model (.glb)")->required()->check(CLI::ExistingFile);
  texture->add_option("--dive", o->dive, "the dive folder")->required()->check(CLI::ExistingDirectory);
  texture->add_option("--poses", o->poses, "TUM trajectory: world_from_camera of the left camera at each frame's time")
      ->required();
  texture->add_option("--frames", o->frames, "the frames to render into (the model's excluded frames, or some of them)")
      ->required();
  texture->add_option("--images", o->images,
                      "a folder (must not exist) for one PNG a view: its corrected image, the model's and the "
                      "baseline's renderings side by side");
  texture->callback([o] {
    const TextureEvaluation evaluation = evaluateTexture(*o);
    nlohmann::json report = scoresJson(evaluation.model);
    report["model"] = o->model;
    report["frames"] = evaluation.frames;
    report["views"] = evaluation.views;
    report["pixels_compared"] = evaluation.pixels_compared;
    report["relit"] = evaluation.relit;
    report["baseline"] = scoresJson(evaluation.baseline);
    report["baseline"]["method"] = "each face from its nearest view, no seam levelling";
    report["seconds"] = evaluation.seconds;
    std::printf("%s\n", report.dump(2).c_str());
  });
}

}  // namespace hullmap::cli
