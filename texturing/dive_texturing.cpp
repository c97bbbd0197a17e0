// SPDX-License-Identifier: GPL-3.0-or-later
#include "dive_texturing.h"

#include <algorithm>
#include <chrono>

#include "core/elapsed.h"
#include "core/error.h"
#include "core/output_check.h"
#include "core/progress.h"
#include "dataset/frame_list.h"
#include "dataset/frame_poses.h"
#include "dataset/loaded_dive.h"
#include "geometry/mesh_ray_caster.h"
#include "gltf/glb_export.h"
#include "selection/view_selection.h"
#include "geometry/face_visibility.h"

namespace hullmap {
namespace {

// How the model's texture was made, in words, for its extras.
std::string methodOf(const DiveTexturingOptions& options) {
  std::string method =
      "each face's view chosen as a Markov random field (largest views, Potts seams) among the views that agree, "
      "each channel through its own exact projection";
  if (options.compensate_lighting) method += "; lighting and attenuation divided out";
  if (options.level_seams && options.level_seams_locally) return method + "; seams levelled globally, then locally";
  if (options.level_seams) return method + "; seams levelled globally";
  if (options.level_seams_locally) return method + "; seams levelled locally";
  return method + "; seams not levelled";
}

}  // namespace

DiveTexturingSummary textureDive(const DiveTexturingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  checkNewFile(options.output);
  const LoadedDive loaded = loadDive(options.dive);
  const std::vector<RigidTransform> poses = framePoses(loaded, options.poses);
  const TriangleMesh mesh = readTriangleMesh(options.mesh);
  DiveTexturingSummary summary;
  if (!options.exclude_frames.empty()) {
    summary.excluded_frames = parseFrameList(options.exclude_frames, loaded.dive.frames.size());
  }
  const std::vector<FrameView> views = frameViews(loaded, poses, summary.excluded_frames);
  if (views.empty()) throw InputError("--exclude-frames " + options.exclude_frames + " leaves no frame to texture from");
  summary.views = views.size();
  summary.faces = mesh.faces.size();

  Progress progress("texture: visibility, lighting, view selection, atlas, seam levelling, model", 6);
  const auto visibility_start = std::chrono::steady_clock::now();
  const MeshRayCaster caster(mesh);
  std::vector<std::vector<FaceView>> visible = visibleViews(mesh, caster, views);
  for (const std::vector<FaceView>& seen : visible) summary.face_views += seen.size();
  summary.seconds_visibility = secondsSince(visibility_start);
  progress.advance();

  // The lighting, fitted to every view's faces: divided out of the
  // texture where asked, and always the judge of which views of a face
  // disagree with the others.
  const auto image_of = [&](size_t v) { return loaded.readColourImage(views[v].frame, views[v].left); };
  const auto lighting_start = std::chrono::steady_clock::now();
  summary.lighting = fitLighting(mesh, views, visible, image_of);
  TextureAtlasOptions atlas = options.atlas;
  if (options.compensate_lighting) atlas.compensate = summary.lighting.model;
  // A face keeps one view at least, however its views disagree.
  for (const auto& [face, view] : summary.lighting.disagreeing) {
    std::vector<FaceView>& seen = visible[face];
    if (seen.size() < 2) continue;
    seen.erase(std::remove_if(seen.begin(), seen.end(), [view = view](const FaceView& v) { return v.view == view; }),
               seen.end());
  }
  summary.seconds_lighting = secondsSince(lighting_start);
  progress.advance();

  const auto selection_start = std::chrono::steady_clock::now();
  summary.selection = pottsViewPerFace(mesh, visible, options.selection);
  const std::vector<int> label = std::move(summary.selection.label);
  summary.selection.label.clear();
  for (size_t f = 0; f < visible.size(); ++f) summary.faces_textured += label[f] != kNoView;
  summary.seconds_selection = secondsSince(selection_start);
  progress.advance();

  const auto atlas_start = std::chrono::steady_clock::now();
  TexturedMesh textured = buildTextureAtlas(mesh, views, label, image_of, atlas);
  summary.charts = textured.charts;
  summary.texels = textured.texels;
  for (const TexturePage& page : textured.pages) summary.pages.emplace_back(page.image.cols, page.image.rows);
  summary.seconds_atlas = secondsSince(atlas_start);
  progress.advance();

  const auto levelling_start = std::chrono::steady_clock::now();
  if (options.level_seams) summary.levelling = levelSeams(textured, options.levelling);
  summary.seconds_levelling = secondsSince(levelling_start);
  const auto local_levelling_start = std::chrono::steady_clock::now();
  if (options.level_seams_locally) summary.local_levelling = levelSeamsLocally(textured, options.local_levelling);
  summary.seconds_local_levelling = secondsSince(local_levelling_start);
  progress.advance();

  const auto writing_start = std::chrono::steady_clock::now();
  const nlohmann::json extras = {
      {"software", "hullmap 0.1.0"},
      {"mesh", options.mesh},
      {"poses", options.poses},
      {"frame", "world frame, metres; the node's translation is the local origin's offset"},
      {"texture", methodOf(options)},
      {"excluded_frames", summary.excluded_frames},
      {"lighting", options.compensate_lighting ? summary.lighting.model.toJson() : nlohmann::json("as the images show it")},
      {"dive", diveDescription(loaded)}};
  writeTexturedGlb(options.output, textured, extras);
  summary.seconds_writing = secondsSince(writing_start);
  progress.advance();
  progress.finish();
  summary.seconds = secondsSince(start);
  return summary;
}

}  // namespace hullmap
