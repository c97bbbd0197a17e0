// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/error.h"
#include "dataset/depth_map_file.h"
#include "depth_errors.h"
#include "heat_map.h"
#include "stereo/covisibility.h"

namespace hullmap::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

cv::Mat1f readDepth(const fs::path& path) { return readDepthMapFile(path.string()); }

struct EvalOptions {
  std::string ground_truth, estimate, error_map, rig;
};

// The right camera's true depth map beside a left one's: the simulator
// names them left_FRAME.tiff and right_FRAME.tiff.
fs::path rightTruthBeside(const fs::path& left_truth) {
  const std::string name = left_truth.filename().string();
  if (name.rfind("left_", 0) != 0) {
    throw InputError(left_truth.string() + ": not named left_FRAME.tiff, so its right camera's ground truth is unknown");
  }
  return left_truth.parent_path() / ("right_" + name.substr(5));
}

void runEval(const EvalOptions& options) {
  // Refused before any frame is read, not after all of them.
  if (!options.error_map.empty() && fs::exists(options.error_map)) {
    throw InputError(options.error_map + ": already exists; choose a new --error-map");
  }
  std::vector<fs::path> estimates;
  for (const fs::directory_entry& entry : fs::directory_iterator(options.estimate)) {
    const std::string name = entry.path().filename().string();
    if (entry.path().extension() == ".tiff" && name.find("_confidence") == std::string::npos) estimates.push_back(entry.path());
  }
  std::sort(estimates.begin(), estimates.end());
  if (estimates.empty()) throw InputError(options.estimate + ": holds no depth maps (*.tiff)");
  std::optional<StereoRig> rig;
  if (!options.rig.empty()) rig = loadRigAndWarn(options.rig).rig;
  DepthErrors errors;
  for (const fs::path& estimate_path : estimates) {
    const fs::path truth_path = fs::path(options.ground_truth) / estimate_path.filename();
    if (!fs::exists(truth_path)) {
      throw InputError(truth_path.string() + ": missing (the estimate " + estimate_path.string() + " has no ground truth)");
    }
    const cv::Mat1f truth = readDepth(truth_path);
    std::optional<cv::Mat1b> covisible;
    if (rig) {
      const fs::path right_truth_path = rightTruthBeside(truth_path);
      if (!fs::exists(right_truth_path)) throw InputError(right_truth_path.string() + ": missing (needed by --rig)");
      try {
        covisible = covisibleMask(*rig, truth, readDepth(right_truth_path));
      } catch (const InputError& error) {
        throw InputError(right_truth_path.string() + ": " + error.what());
      }
    }
    try {
      errors.add(readDepth(estimate_path), truth, covisible ? &*covisible : nullptr);
    } catch (const InputError& error) {
      throw InputError(estimate_path.string() + ": " + error.what());
    }
  }
  json report = errors.summary();
  report["frames"] = estimates.size();
  std::printf("%s\n", report.dump(2).c_str());
  if (!options.error_map.empty()) {
    writeHeatMapPng(options.error_map, errors.errorMap(), "mean depth error per 16 px cell", "%", ExistingFile::kKeep);
  }
}

}  // namespace

void addEvalCommands(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "evaluate results against ground truth");
  eval->require_subcommand(1);
  auto o = std::make_shared<EvalOptions>();
  CLI::App* depth = eval->add_subcommand(
      "depth",
      "depth maps against ground truth, matched by file name: prints JSON with the completeness (pixels "
      "with a true depth that have an estimate), the mean and median absolute error, the fractions of "
      "estimated pixels off by more than 1 %, 2 % and 5 % of the depth, over all and per region (centre, edges, "
      "corners: within a fifth of the image's sides); with --rig also the completeness over the covisible "
      "pixels (whose true surface point the right camera sees too, from both cameras' true depth maps "
      "right_FRAME.tiff beside left_FRAME.tiff, with an occlusion test) and the estimates outside them; "
      "--error-map writes the mean relative error per 16 px cell as a PNG.\n\n"
      "Example:\n  hullmap eval depth --gt demo-dive/ground_truth/depth --est demo-dive/stereo/depth "
      "--rig demo-dive/rig.json");
  depth->add_option("--gt", o->ground_truth, "folder of true depth maps (float32 TIFF)")->required()->check(CLI::ExistingDirectory);
  depth->add_option("--est", o->estimate, "folder of estimated depth maps of the same names")->required()->check(CLI::ExistingDirectory);
  depth->add_option("--error-map", o->error_map, "PNG heat map of the error to write (must not exist)");
  depth->add_option("--rig", o->rig, "the rig that took the images (file or 'default'), for the covisible pixels");
  depth->callback([o] { runEval(*o); });
  addEvalMeshCommand(*eval);
  addEvalTextureCommand(*eval);
  addEvalPosesCommand(*eval);
  addEvalCoverageCommand(*eval);
}

}  // namespace hullmap::cli
