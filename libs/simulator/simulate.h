// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dataset/dive.h"
#include "simulator/hull_condition.h"

namespace hullmap {

struct SimulationOptions {
  std::string preset = "demo";   // simulationPresets()
  std::string output_folder;     // must not exist yet
  std::optional<int> frames;     // at most this many frames
  std::uint64_t seed = 1;
  std::optional<double> standoff_m;
  double standoff_wander_m = 0;  // the hull presets' stand-off drifts by up to this (survey.h)
  ImageEncoding encoding = ImageEncoding::kRgb;
  int bit_depth = 8;
  double exposure_s = 0;         // > 0: motion blur over this exposure
  std::string water_type = "3C"; // Jerlov's (jerlov_water.h): coastal 3C is harbour-like
  HullCondition condition = HullCondition::kInService;  // --fouling: normal, or none for a freshly painted hull
  std::string rig = "default";   // the rig that takes the hull presets' images: "default" or a rig file with an environment
  std::optional<std::string> calibration_board;  // the calibration preset's: checkerboard (unless told) or charuco
};

struct SimulationReport {
  int frames = 0;
  double seconds_per_stereo_pair = 0;  // both images, both depth maps, encoding and writing
  double seconds_rendering_per_stereo_pair = 0;  // the two images alone
};

std::vector<std::string> simulationPresets();

// Simulates a dive with the options' rig and writes it as a dive folder
// (README): left/ and right/ PNG images, rig.json, dive.json, and beside
// them ground_truth/ with the left camera's world_from_camera poses (TUM),
// a float32 depth map (TIFF, metres, camera-frame z; 0 where no hull) per
// frame and camera, and hull.json (the hull form, the appearance seed and
// the hull's condition).
// Assembled under a temporary name and renamed at the end. Shows progress.
SimulationReport simulateDive(const SimulationOptions& options);

}  // namespace hullmap
