// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "evaluation/colour_steps.h"

namespace hullmap {

struct TextureEvaluationOptions {
  std::string model;   // .glb that `hullmap texture` wrote, with the frames below excluded
  std::string dive;
  std::string poses;   // TUM: world_from_camera of the left camera
  std::string frames;  // the frames to render into (dataset/frame_list.h)
  std::string images;  // a folder to write each view's comparison into (must not exist); empty: none
  int baseline_max_texture_px = 8192;  // the baseline's pages: the largest, so that any chart a model has fits
};

// One texture's figures over the compared pixels.
struct TextureScores {
  double psnr_db = 0, ssim = 0;
  ColourSteps steps;
};

struct TextureEvaluation {
  std::vector<size_t> frames;
  size_t views = 0;          // rendered: both cameras of each frame
  long pixels_compared = 0;  // pixels both textures cover, over every view
  bool relit = false;        // the model's texture had its lighting divided out, and was relit for each view
  TextureScores model, baseline;
  double seconds = 0;
};

// Renders the model into frames it was not textured from (both cameras;
// model_rendering.h) and compares each with the frame's own image freed
// of chromatic aberration by the model's surface (image_restoration.h); a
// texture with its lighting divided out (`texture --attenuation
// compensate`, its model in the extras) is relit for each view first.
// PSNR and SSIM (image_similarity.h) over the pixels that both the model
// and the baseline cover. Side by side, from the same mesh (the model's,
// welded again) and the same views: a baseline that textures each face
// from its nearest view (selection/view_selection.h), with no seam
// levelling. Each texture's colour steps across seams and inside charts
// (colour_steps.h). With `images`, that folder gets one PNG a view,
// FRAME_left.png and FRAME_right.png: the frame's corrected image, the
// model's rendering and the baseline's side by side (black where a
// texture does not cover). InputError naming the file and the problem, before
// any rendering: a model that cannot be read, a frame the model was
// textured from (`hullmap texture --exclude-frames` keeps frames apart),
// an images folder that exists, and whatever textureDive refuses of the dive and the poses. Shows progress.
TextureEvaluation evaluateTexture(const TextureEvaluationOptions& options);

}  // namespace hullmap
