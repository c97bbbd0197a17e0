// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>

namespace hullmap::cli {

struct RenderBenchmark {
  std::string preset;
  int samples_per_pixel = 0, threads = 0, pairs = 0, width = 0, height = 0;
  double seconds_per_pair = 0, first_pair_seconds = 0, depth_seconds_per_pair = 0, rays_per_second = 0;
  std::size_t atlas_peak_bytes = 0, peak_resident_bytes = 0;
};

// Renders `frames` stereo pairs of a hull preset after a first one that
// builds the surface atlas, timing the images and the depth maps apart.
RenderBenchmark benchmarkRendering(const std::string& preset, int frames);
std::string toJson(const RenderBenchmark& result);

// `hullmap bench render`.
void addBenchRenderCommand(CLI::App& bench);

}  // namespace hullmap::cli
