// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/texture_evaluation.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>

#include "atlas/texture_atlas.h"
#include "core/elapsed.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/staging_folder.h"
#include "dataset/frame_list.h"
#include "dataset/frame_poses.h"
#include "dataset/image_file.h"
#include "evaluation/image_similarity.h"
#include "evaluation/model_rendering.h"
#include "gltf/glb_import.h"
#include "radiometry/lighting_model.h"
#include "restoration/image_restoration.h"
#include "selection/view_selection.h"
#include "geometry/face_visibility.h"

namespace hullmap {
namespace {

// A compensated texture's rendering with its lighting put back
// (radiometry/lighting_model.h): each covered pixel's linear intensity
// times its gain in the view, at the distance and incidence of the point
// it sees, so that it can be compared with what the camera recorded.
void relight(RenderedModel& rendered, const TriangleMesh& mesh, const LightingModel& lighting, const FrameView& view) {
  const Eigen::Matrix3d camera_from_world = view.camera_from_world.rotation.toRotationMatrix();
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < rendered.colour.rows; ++v) {
    for (int u = 0; u < rendered.colour.cols; ++u) {
      if (!rendered.covered(v, u)) continue;
      const cv::Vec3f& p = rendered.surface(v, u);
      const Eigen::Vector3d point(p[0], p[1], p[2]);
      const auto& [a, b, c] = mesh.faces[rendered.face(v, u)];
      const Eigen::Vector3d normal =
          camera_from_world * (mesh.positions[b] - mesh.positions[a]).cross(mesh.positions[c] - mesh.positions[a]).cast<double>();
      const double distance = point.norm(), cos_incidence = cosOfIncidence(normal, point);
      for (int channel = 0; channel < 3; ++channel) {
        const double gain = lighting.gain(channel, view.left, Eigen::Vector2d(u, v), view.camera->imageSize(), distance,
                                          cos_incidence);
        uchar& value = rendered.colour(v, u)[channel];
        value = static_cast<uchar>(storedValue(linearIntensity(value) * gain));
      }
    }
  }
}

// The frames the model was textured without, as its extras record them.
std::vector<size_t> excludedFrames(const TexturedModel& model, const std::string& path) {
  const auto found = model.extras.find("excluded_frames");
  if (found == model.extras.end() || !found->is_array()) return {};
  std::vector<size_t> frames;
  for (const auto& frame : *found) {
    if (!frame.is_number_unsigned()) throw InputError(path + ": asset.extras.excluded_frames is not a list of frames");
    frames.push_back(frame.get<size_t>());
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

}  // namespace

TextureEvaluation evaluateTexture(const TextureEvaluationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const TexturedModel model = readTexturedGlb(options.model);
  const LoadedDive loaded = loadDive(options.dive);
  const std::vector<RigidTransform> poses = framePoses(loaded, options.poses);
  TextureEvaluation evaluation;
  evaluation.frames = parseFrameList(options.frames, loaded.dive.frames.size());
  const std::vector<size_t> excluded = excludedFrames(model, options.model);
  for (const size_t frame : evaluation.frames) {
    if (!std::binary_search(excluded.begin(), excluded.end(), frame)) {
      throw InputError(options.model + ": frame " + std::to_string(frame) +
                       " was textured from, so it cannot judge the texture (texture with --exclude-frames " +
                       options.frames + ")");
    }
  }
  std::unique_ptr<StagingFolder> images;
  if (!options.images.empty()) images = std::make_unique<StagingFolder>(options.images);
  std::optional<LightingModel> lighting;
  if (const auto found = model.extras.find("lighting"); found != model.extras.end() && found->is_object()) {
    lighting = LightingModel::fromJson(*found, options.model + ": asset.extras.lighting");
  }
  evaluation.relit = lighting.has_value();
  const WeldedModel welded = weldModel(model.textured);
  if (welded.mesh.faces.empty()) throw InputError(options.model + ": a model without faces");

  Progress progress("eval texture: baseline, views", 1 + 2 * static_cast<long>(evaluation.frames.size()));
  const MeshRayCaster caster(welded.mesh);
  const std::vector<FrameView> texturing_views = frameViews(loaded, poses, excluded);
  TextureAtlasOptions baseline_atlas;
  baseline_atlas.max_page_px = options.baseline_max_texture_px;
  const TexturedMesh baseline = buildTextureAtlas(
      welded.mesh, texturing_views,
      nearestViewPerFace(welded.mesh, texturing_views, visibleViews(welded.mesh, caster, texturing_views)),
      [&](size_t v) { return loaded.readColourImage(texturing_views[v].frame, texturing_views[v].left); },
      baseline_atlas);
  const WeldedModel baseline_welded = weldModel(baseline);
  const MeshRayCaster baseline_caster(baseline_welded.mesh);
  progress.advance();

  // Every view to render into: both cameras of each chosen frame; each
  // camera's rays once.
  std::vector<FrameView> views;
  {
    std::vector<size_t> others;
    for (size_t k = 0; k < poses.size(); ++k) {
      if (!std::binary_search(evaluation.frames.begin(), evaluation.frames.end(), k)) others.push_back(k);
    }
    views = frameViews(loaded, poses, others);
  }
  std::map<const RefractiveCamera*, PixelRays> rays_of;
  ImageSimilarity model_similarity, baseline_similarity;
  for (const FrameView& view : views) {
    const auto rays = rays_of.try_emplace(view.camera.get(), *view.camera, Channel::kGreen).first;
    RenderedModel rendered = renderModel(model.textured, welded, caster, rays->second, view.world_from_camera);
    if (lighting) relight(rendered, welded.mesh, *lighting, view);
    const RenderedModel rendered_baseline =
        renderModel(baseline, baseline_welded, baseline_caster, rays->second, view.world_from_camera);
    const cv::Mat3b reference =
        withoutChromaticAberration(loaded.readColourImage(view.frame, view.left), *view.camera, rendered.surface);
    const cv::Mat1b both = rendered.covered & rendered_baseline.covered;
    model_similarity.add(rendered.colour, reference, both);
    baseline_similarity.add(rendered_baseline.colour, reference, both);
    if (images) {
      cv::Mat3b side_by_side;
      cv::hconcat(std::vector<cv::Mat>{reference, rendered.colour, rendered_baseline.colour}, side_by_side);
      char name[64];
      std::snprintf(name, sizeof name, "%06zu_%s.png", view.frame, view.left ? "left" : "right");
      writeImageFile(images->path() / name, side_by_side);
    }
    progress.advance();
  }
  progress.finish();
  if (images) images->commit();
  evaluation.views = views.size();
  evaluation.pixels_compared = model_similarity.pixels();
  evaluation.model = {model_similarity.psnrDb(), model_similarity.ssim(), colourSteps(model.textured, welded)};
  evaluation.baseline = {baseline_similarity.psnrDb(), baseline_similarity.ssim(), colourSteps(baseline, baseline_welded)};
  evaluation.seconds = secondsSince(start);
  return evaluation;
}

}  // namespace hullmap
