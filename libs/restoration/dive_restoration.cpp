// SPDX-License-Identifier: GPL-3.0-or-later
#include "restoration/dive_restoration.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <utility>

#include "camera/pixel_rays.h"
#include "core/atomic_file.h"
#include "core/elapsed.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/staging_folder.h"
#include "dataset/depth_map_file.h"
#include "dataset/frame_list.h"
#include "dataset/frame_poses.h"
#include "dataset/image_file.h"
#include "dataset/loaded_dive.h"
#include "dataset/triangle_mesh.h"
#include "geometry/mesh_ray_caster.h"
#include "restoration/image_restoration.h"
#include "restoration/surface_in_view.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

// One camera of the rig with one water: its model, green rays and pinhole.
struct RestoringCamera {
  std::shared_ptr<const RefractiveCamera> camera;
  std::shared_ptr<const PixelRays> rays;
  VirtualPinhole pinhole;
};

RestoringCamera restoringCamera(std::shared_ptr<const RefractiveCamera> camera) {
  RestoringCamera restoring;
  restoring.camera = std::move(camera);
  restoring.rays = std::make_shared<const PixelRays>(*restoring.camera, Channel::kGreen);
  restoring.pinhole = virtualPinholeOf(*restoring.camera);
  return restoring;
}

// The misalignments of a channel, collected over frames.
struct Misalignments {
  std::vector<float> before, after;
};

ChannelMisalignment summarise(std::vector<float>& values) {
  ChannelMisalignment summary;
  summary.pixels = static_cast<long>(values.size());
  if (values.empty()) return summary;
  std::sort(values.begin(), values.end());
  const auto at = [&](double q) { return values[std::min(values.size() - 1, static_cast<size_t>(q * values.size()))]; };
  summary.median_px = at(0.5);
  summary.p99_px = at(0.99);
  summary.max_px = values.back();
  return summary;
}

// Against the true depth of each pixel: where red and blue truly see the
// green channel's surface point, against the raw pixel (before) and the
// corrected sample (after). Pixels without a true depth or surface skipped.
void measureMisalignment(const RefractiveCamera& camera, const PixelRays& rays, const cv::Mat1f& true_depth,
                         const cv::Mat3f& surface, Misalignments& red, Misalignments& blue) {
  // Every 4th pixel each way: the misalignment is smooth over the image.
  constexpr int kStep = 4;
  for (int v = 0; v < surface.rows; v += kStep) {
    for (int u = 0; u < surface.cols; u += kStep) {
      const float z = true_depth(v, u);
      const cv::Vec3f& s = surface(v, u);
      if (!(z > 0) || !std::isfinite(s[0])) continue;
      const std::optional<Eigen::Vector3f> truth = rays.pointAtDepth(u, v, z);
      if (!truth) continue;
      const Eigen::Vector3d true_point = truth->cast<double>(), mesh_point(s[0], s[1], s[2]);
      for (auto [channel, misalignments] : {std::pair{Channel::kRed, &red}, std::pair{Channel::kBlue, &blue}}) {
        const std::optional<Eigen::Vector2d> seen = camera.project(true_point, channel);
        const std::optional<Eigen::Vector2d> sampled = camera.project(mesh_point, channel);
        if (!seen || !sampled) continue;
        misalignments->before.push_back(static_cast<float>((*seen - Eigen::Vector2d(u, v)).norm()));
        misalignments->after.push_back(static_cast<float>((*seen - *sampled).norm()));
      }
    }
  }
}

nlohmann::json pinholeJson(const VirtualPinhole& pinhole, const RigidTransform& world_from_camera, double timestamp_s) {
  RigidTransform world_from_pinhole = world_from_camera;
  world_from_pinhole.translation = world_from_camera * pinhole.centre;
  const Eigen::Quaterniond& q = world_from_pinhole.rotation;
  return {{"model", "pinhole"},
          {"width", pinhole.size.width},
          {"height", pinhole.size.height},
          {"fx", pinhole.focal_px},
          {"fy", pinhole.focal_px},
          {"cx", pinhole.principal_point.x()},
          {"cy", pinhole.principal_point.y()},
          {"centre_in_camera_m", {pinhole.centre.x(), pinhole.centre.y(), pinhole.centre.z()}},
          {"timestamp_s", timestamp_s},
          {"world_from_camera",
           {{"translation_m", {world_from_pinhole.translation.x(), world_from_pinhole.translation.y(),
                               world_from_pinhole.translation.z()}},
            {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}}}};
}

nlohmann::json misalignmentJson(const ChannelMisalignment& m) {
  return {{"pixels", m.pixels}, {"median_px", m.median_px}, {"p99_px", m.p99_px}, {"max_px", m.max_px}};
}

}  // namespace

DiveRestorationSummary restoreDive(const DiveRestorationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const LoadedDive loaded = loadDive(options.dive);
  const std::vector<RigidTransform> poses = framePoses(loaded, options.poses);
  const std::vector<size_t> frames = parseFrameList(options.frames, loaded.dive.frames.size());
  const TriangleMesh mesh = readTriangleMesh(options.mesh);
  StagingFolder staging(options.output);
  const fs::path out = staging.path();
  for (const char* kind : {"corrected", "pinhole"}) {
    for (const char* side : {"left", "right"}) fs::create_directories(out / kind / side);
  }
  const MeshRayCaster caster(mesh);

  // The cameras of each run of frames in alike water, made when first needed.
  const LoadedDive::FrameRigs rigs = loaded.frameRigs();
  std::map<size_t, std::array<RestoringCamera, 2>> cameras;

  const fs::path true_depth_folder = fs::path(options.dive) / "ground_truth" / "depth";
  DiveRestorationSummary summary;
  Misalignments red, blue;
  Progress progress("restore: frames", static_cast<long>(frames.size()));
  for (const size_t k : frames) {
    const size_t run = rigs.run_of[k];
    if (!cameras.count(run)) {
      const std::shared_ptr<const StereoRig>& rig = rigs.rig_of[k];
      cameras.emplace(run, std::array<RestoringCamera, 2>{restoringCamera({rig, &rig->left}),
                                                          restoringCamera({rig, &rig->right})});
    }
    const RigidTransform world_from_right = poses[k] * loaded.rig.right_from_left.inverse();
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      const RestoringCamera& restoring = cameras.at(run)[side];
      const RigidTransform& world_from_camera = left ? poses[k] : world_from_right;
      const cv::Mat3b raw = loaded.readColourImage(k, left);
      const cv::Mat3f surface = surfaceInView(*restoring.rays, world_from_camera, caster);
      long corrected = 0;
      const cv::Mat3b restored = withoutChromaticAberration(raw, *restoring.camera, surface, &corrected);
      const cv::Mat4b pinhole_image =
          distortionFreeImage(raw, *restoring.camera, restoring.pinhole, world_from_camera, caster);
      const std::string name = frameFileStem(k);
      const char* side_name = left ? "left" : "right";
      writeImageFile(out / "corrected" / side_name / (name + ".png"), restored);
      writeImageFile(out / "pinhole" / side_name / (name + ".png"), pinhole_image);
      writeFileAtomically((out / "pinhole" / side_name / (name + ".json")).string(),
                          pinholeJson(restoring.pinhole, world_from_camera, loaded.dive.frames[k].timestamp_s).dump(2) +
                              "\n");
      summary.pixels += static_cast<long>(raw.total());
      summary.pixels_corrected += corrected;
      std::vector<cv::Mat> channels;
      cv::split(pinhole_image, channels);
      summary.pinhole_pixels_seen += cv::countNonZero(channels[3]);
      const fs::path true_depth = true_depth_folder / (std::string(side_name) + "_" + name + ".tiff");
      if (fs::exists(true_depth)) {
        measureMisalignment(*restoring.camera, *restoring.rays, readDepthMapFile(true_depth.string(), raw.cols, raw.rows),
                            surface, red, blue);
      }
    }
    ++summary.frames;
    progress.advance();
  }
  progress.finish();
  summary.red_before = summarise(red.before);
  summary.red_after = summarise(red.after);
  summary.blue_before = summarise(blue.before);
  summary.blue_after = summarise(blue.after);
  summary.seconds = secondsSince(start);
  const nlohmann::json report = {
      {"dive", options.dive},
      {"poses", options.poses},
      {"mesh", options.mesh},
      {"frames", summary.frames},
      {"pixels", summary.pixels},
      {"pixels_corrected", summary.pixels_corrected},
      {"pinhole_pixels_seen", summary.pinhole_pixels_seen},
      {"misalignment_against_true_depth",
       {{"red_before", misalignmentJson(summary.red_before)},
        {"red_after", misalignmentJson(summary.red_after)},
        {"blue_before", misalignmentJson(summary.blue_before)},
        {"blue_after", misalignmentJson(summary.blue_after)}}},
      {"seconds", summary.seconds}};
  writeFileAtomically((out / "restore.json").string(), report.dump(2) + "\n");
  staging.commit();
  return summary;
}

}  // namespace hullmap
