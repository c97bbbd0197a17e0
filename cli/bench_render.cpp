// SPDX-License-Identifier: GPL-3.0-or-later
#include "bench_render.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "core/progress.h"
#include "core/robust_statistics.h"
#include "process_memory.h"
#include "rig/default_rig.h"
#include "simulator/depth_render.h"
#include "simulator/hull_dive_plan.h"
#include "simulator/hull_scene.h"

namespace hullmap::cli {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

RenderBenchmark benchmarkRendering(const std::string& preset, int frames) {
  SimulationOptions options;
  options.preset = preset;
  options.frames = frames + 1;  // the first frame builds the surface atlas, timed apart
  const StereoRig rig = defaultRig();
  const HullDivePlan plan = planHullDive(options, rig, defaultRigOptics());
  const HullAppearance appearance(options.seed, plan.structure);
  HullScene scene(plan.hull, appearance);
  RenderBenchmark result;
  result.preset = preset;
  result.samples_per_pixel = plan.render.samples_per_axis * plan.render.samples_per_axis;
  result.threads = omp_get_max_threads();
  std::vector<double> pair_seconds, depth_seconds;
  Progress progress("bench render " + preset, static_cast<long>(plan.poses.size()));
  for (size_t i = 0; i < plan.poses.size(); ++i) {
    scene.atlas().beginFrame();
    const auto [left, right] = stereoExposure(plan, i, rig);
    const auto start = std::chrono::steady_clock::now();
    renderImage(scene, plan.water, rig.left, left, plan.render, 2 * i + 1);
    renderImage(scene, plan.water, rig.right, right, plan.render, 2 * i + 2);
    const double images = secondsSince(start);
    const auto depth_start = std::chrono::steady_clock::now();
    renderDepth(scene, rig.left, left.open);
    renderDepth(scene, rig.right, right.open);
    const double depths = secondsSince(depth_start);
    if (i == 0) {
      result.first_pair_seconds = images;
    } else {
      pair_seconds.push_back(images);
      depth_seconds.push_back(depths);
    }
    result.atlas_peak_bytes = std::max(result.atlas_peak_bytes, scene.atlas().residentBytes());
    progress.advance();
  }
  progress.finish();
  result.pairs = static_cast<int>(pair_seconds.size());
  result.seconds_per_pair = median(pair_seconds);
  result.depth_seconds_per_pair = median(depth_seconds);
  const ImageSize& size = rig.left.imageSize();
  result.width = size.width;
  result.height = size.height;
  result.rays_per_second = 2.0 * size.width * size.height * result.samples_per_pixel * 3 / result.seconds_per_pair;
  result.peak_resident_bytes = static_cast<std::size_t>(peakResidentBytes());
  return result;
}

std::string toJson(const RenderBenchmark& r) {
  const nlohmann::json document{{"benchmark", "render"},
                                {"preset", r.preset},
                                {"image", std::to_string(r.width) + "x" + std::to_string(r.height) +
                                              ", both cameras, 3 channels traced apart"},
                                {"samples_per_pixel", r.samples_per_pixel},
                                {"threads", r.threads},
                                {"timed_pairs", r.pairs},
                                {"seconds_per_stereo_pair", r.seconds_per_pair},
                                {"stereo_pairs_per_second", 1 / r.seconds_per_pair},
                                {"first_pair_seconds_with_atlas_build", r.first_pair_seconds},
                                {"depth_maps_seconds_per_pair", r.depth_seconds_per_pair},
                                {"rays_per_second", r.rays_per_second},
                                {"atlas_peak_bytes", r.atlas_peak_bytes},
                                {"peak_resident_bytes", r.peak_resident_bytes}};
  return document.dump(2);
}

void addBenchRenderCommand(CLI::App& bench) {
  struct Options {
    std::string preset = "demo";
    int frames = 4;
  };
  auto options = std::make_shared<Options>();
  CLI::App* render = bench.add_subcommand(
      "render",
      "simulator rendering speed: stereo pairs of a hull preset traced per channel with its samples "
      "per pixel, the first pair (which builds the surface atlas) timed apart; the median of the "
      "rest, and memory; prints one JSON object.\n\n"
      "Example:\n  hullmap bench render --preset demo --frames 4");
  render->add_option("--preset", options->preset, "tiny, demo or survey")
      ->check(CLI::IsMember(hullDivePresets()))
      ->capture_default_str();
  render->add_option("--frames", options->frames, "timed stereo pairs (at most the preset's frames less one)")->check(CLI::Range(1, 1000))->capture_default_str();
  render->callback([options] { std::cout << toJson(benchmarkRendering(options->preset, options->frames)) << std::endl; });
}

}  // namespace hullmap::cli
