// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/simulate.h"

#include <chrono>
#include <filesystem>
#include <set>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/staging_folder.h"
#include "dataset/dive.h"
#include "dataset/image_file.h"
#include "rig/rig_file.h"
#include "simulator/calibration_set.h"
#include "simulator/depth_render.h"
#include "simulator/hull_mesh.h"
#include "simulator/hull_scene.h"
#include "simulator/image_encoding.h"
#include "simulator/renderer.h"
#include "simulator/hull_dive_plan.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

// Widens a patch of hull to take in what a camera at a pose sees: where the
// rays round its image's border meet the moulded hull, with a margin for
// the relief's parallax.
void growToFootprint(SurfacePatch& patch, const HullForm& hull, const RefractiveCamera& camera,
                     const RigidTransform& world_from_camera) {
  const ImageSize& size = camera.imageSize();
  std::vector<Eigen::Vector2d> border;
  constexpr int kSteps = 32;
  for (int k = 0; k <= kSteps; ++k) {
    const double u = -0.5 + k * (size.width / static_cast<double>(kSteps));
    const double v = -0.5 + k * (size.height / static_cast<double>(kSteps));
    border.insert(border.end(), {{u, -0.5}, {u, size.height - 0.5}, {-0.5, v}, {size.width - 0.5, v}});
  }
  for (const Eigen::Vector2d& pixel : border) {
    const std::optional<Ray> ray = camera.backproject(pixel, Channel::kGreen);
    if (!ray) continue;
    const std::optional<HullHit> hit =
        intersectHull(hull, world_from_camera * ray->origin, world_from_camera.rotation * ray->direction);
    if (!hit) continue;
    constexpr double kMarginM = 0.02;
    patch.x0 = std::min(patch.x0, hit->x - kMarginM);
    patch.x1 = std::max(patch.x1, hit->x + kMarginM);
    patch.s0 = std::min(patch.s0, hit->s - kMarginM);
    patch.s1 = std::max(patch.s1, hit->s + kMarginM);
  }
  patch.x0 = std::max(patch.x0, 0.0);
  patch.x1 = std::min(patch.x1, hull.length_m);
  patch.s0 = std::max(patch.s0, 0.0);
  patch.s1 = std::min(patch.s1, hull.sectionLength());
}

// The Level of Fouling regions of the mesh's faces, as JSON.
nlohmann::json foulingRegions(const HullAppearance& appearance, const std::set<int>& regions) {
  nlohmann::json list = nlohmann::json::array();
  for (int region : regions) {
    list.push_back({{"region", region},
                    {"name", appearance.regionName(region)},
                    {"level_of_fouling", appearance.levelOfFouling(region)},
                    {"macrofouling_cover_percent", appearance.macrofoulingCover(region)}});
  }
  return {{"format", "hullmap-fouling-regions/1"},
          {"scale", "Level of Fouling, Floerl et al. 2005: 0 none, 1 slime, 2 1-5 %, 3 6-15 %, 4 16-40 %, 5 41-100 % macrofouling cover"},
          {"regions", list}};
}

}  // namespace

std::vector<std::string> simulationPresets() {
  std::vector<std::string> presets = hullDivePresets();
  presets.push_back("calibration");
  return presets;
}

SimulationReport simulateDive(const SimulationOptions& options) {
  if (options.preset == "calibration") {
    if (options.rig != "default") throw InputError("--rig applies to the hull presets only; the calibration set uses the default rig");
    return simulateCalibrationSet(options);
  }
  if (options.calibration_board) throw InputError("--board applies to the calibration preset only");
  // The water's colours depend on the channels' wavelengths, so the rig
  // must say what its indices are computed from, not just give them.
  const LoadedRig loaded = loadRigWithOptics(options.rig);
  if (!loaded.optics) {
    throw InputError(options.rig + ": gives its media as numbers; the simulator needs an environment and wavelengths");
  }
  const StereoRig& rig = loaded.rig;
  const RigOptics& rig_optics = *loaded.optics;
  const HullDivePlan plan = planHullDive(options, rig, rig_optics);
  const std::vector<StampedPose>& poses = plan.poses;
  const HullAppearance appearance(options.seed, plan.structure, options.condition);
  HullScene scene(plan.hull, appearance);
  StagingFolder staging_folder(options.output_folder);  // all or nothing
  const fs::path& staging = staging_folder.path();
  SimulationReport report;
  try {
    for (const char* folder : {"left", "right", "ground_truth/depth"}) fs::create_directories(staging / folder);
    Dive dive;
    dive.rig = "rig.json";
    writeRigFile(rig, (staging / "rig.json").string(), rig_optics);
    Progress progress("simulate " + options.preset, static_cast<long>(poses.size()));
    const auto start = std::chrono::steady_clock::now();
      const std::string extension = ".png";  // 8 or 16 bits, one or three channels
    dive.encoding = options.encoding;
    dive.bit_depth = options.bit_depth;
    double rendering_seconds = 0;
    SurfacePatch seen{INFINITY, -INFINITY, INFINITY, -INFINITY};
    for (size_t i = 0; i < poses.size(); ++i) {
      scene.atlas().beginFrame();
      const auto [left, right] = stereoExposure(plan, i, rig);
      const std::string stem = frameFileStem(i);
      const auto render_start = std::chrono::steady_clock::now();
      const cv::Mat3f left_image = renderImage(scene, plan.water, rig.left, left, plan.render, 2 * i + 1);
      const cv::Mat3f right_image = renderImage(scene, plan.water, rig.right, right, plan.render, 2 * i + 2);
      rendering_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - render_start).count();
      writeImageFile(staging / "left" / (stem + extension), encodeImage(left_image, options.encoding, options.bit_depth));
      writeImageFile(staging / "right" / (stem + extension), encodeImage(right_image, options.encoding, options.bit_depth));
      writeImageFile(staging / "ground_truth" / "depth" / ("left_" + stem + ".tiff"),
                     renderDepth(scene, rig.left, left.open));
      writeImageFile(staging / "ground_truth" / "depth" / ("right_" + stem + ".tiff"),
                     renderDepth(scene, rig.right, right.open));
      dive.frames.push_back({poses[i].timestamp_s, "left/" + stem + extension, "right/" + stem + extension});
      growToFootprint(seen, plan.hull, rig.left, left.open);
      growToFootprint(seen, plan.hull, rig.right, right.open);
      progress.advance();
    }
    report.seconds_rendering_per_stereo_pair = rendering_seconds / poses.size();
    progress.finish();
    report.frames = static_cast<int>(poses.size());
    report.seconds_per_stereo_pair =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / poses.size();
    writeFileAtomically((staging / "ground_truth" / "poses.tum").string(), trajectoryToTum(poses));
    nlohmann::json hull{{"format", "hullmap-simulated-hull/1"},
                              {"length_m", plan.hull.length_m},
                              {"half_beam_m", plan.hull.half_beam_m},
                              {"draft_m", plan.hull.draft_m},
                              {"bilge_radius_m", plan.hull.bilge_radius_m},
                              {"appearance_seed", options.seed},
                              {"fouling", hullConditionName(options.condition)},
                              {"butt_welds", {{"x_offset_m", plan.structure.butt_offset_m},
                                              {"spacing_m", plan.structure.butt_spacing_m}}},
                              {"seam_welds", {{"spacing_m", plan.structure.seam_spacing_m}}},
                              {"mesh", "hull_mesh.ply"},
                              {"regions", "regions.json"}};
    if (const std::optional<SeaChest>& chest = plan.structure.sea_chest) {
      hull["sea_chest"] = {{"x_m", {chest->x_start_m, chest->x_end_m}},
                           {"s_m", {chest->s_start_m, chest->s_end_m}},
                           {"recess_m", chest->recess_m}};
    }
    writeFileAtomically((staging / "ground_truth" / "hull.json").string(), hull.dump(2) + "\n");
    // How the images were lit and veiled, for the texturing stage's fitted
    // lighting to be judged by.
    nlohmann::json light{{"format", "hullmap-simulated-light/1"},
                         {"water_type", options.water_type},
                         {"model", "I = cos^4(air angle) [albedo P cos^k(off axis) cos(incidence) exp(-beta_D (z + r)) / r^2 "
                                   "+ B_inf (1 - exp(-beta_B z))], stored with a 2.2 gamma"},
                         {"light_power", plan.render.light_power},
                         {"beam_exponent", plan.render.beam_exponent},
                         {"noise_sigma", plan.render.noise_sigma}};
    for (const Channel channel : kAllChannels) {
      light["direct_attenuation_per_m"][channelName(channel)] = plan.water.direct_attenuation_per_m[channel];
      light["backscatter_per_m"][channelName(channel)] = plan.water.backscatter_per_m[channel];
      light["veiling_light"][channelName(channel)] = plan.water.veiling_light[channel];
    }
    writeFileAtomically((staging / "ground_truth" / "light.json").string(), light.dump(2) + "\n");
    if (!(seen.x1 > seen.x0)) throw RuntimeFailure("the cameras never saw the hull");
    const MeshSummary mesh = writeHullMeshPly(plan.hull, appearance, scene.atlas(), seen, plan.mesh_stride_cells,
                                              (staging / "ground_truth" / "hull_mesh.ply").string());
    writeFileAtomically((staging / "ground_truth" / "regions.json").string(),
                        foulingRegions(appearance, mesh.regions).dump(2) + "\n");
    writeFileAtomically((staging / kDiveFileName).string(), diveToJson(dive));
  } catch (const fs::filesystem_error& failure) {
    throw InputError(options.output_folder + ": cannot write the dive: " + failure.what());
  }
  staging_folder.commit();
  return report;
}

}  // namespace hullmap
