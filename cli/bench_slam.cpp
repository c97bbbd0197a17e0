// SPDX-License-Identifier: GPL-3.0-or-later
//
// `hullmap bench slam`: how fast the tracking front end runs (the issue's
// target: 15 stereo frames per second at 1024 x 768 on 2 cores). The
// first frames of a dive are decoded into memory first, so that reading
// PNGs (which `hullmap slam` does on a second thread) is not counted, and
// then tracked from scratch several times: stereo features, the visual
// odometry and its local bundle adjustment, each timed apart.
#include "bench_slam.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/lanes.h"
#include "core/progress.h"
#include "core/robust_statistics.h"
#include "process_memory.h"
#include "slam_tracking.h"

namespace hullmap::cli {
namespace {

struct BenchSlamOptions {
  std::string dive, json;
  int frames = 60, repetitions = 3;
  SlamTrackingOptions tracking;
};

void runSlamBenchmark(const BenchSlamOptions& options) {
  const LoadedDive loaded = loadDive(options.dive);
  printWarnings(loaded.warnings);
  const size_t frames = std::min(static_cast<size_t>(options.frames), loaded.dive.frames.size());
  if (frames < 2) throw InputError(options.dive + ": a benchmark needs two frames at least");
  using Clock = std::chrono::steady_clock;
  const auto decode_start = Clock::now();
  std::vector<std::pair<cv::Mat3b, cv::Mat3b>> images;
  for (size_t k = 0; k < frames; ++k) images.emplace_back(loaded.readColourImage(k, true), loaded.readColourImage(k, false));
  const double decode_s = std::chrono::duration<double>(Clock::now() - decode_start).count();

  Progress progress("bench slam", static_cast<long>(frames * options.repetitions));
  nlohmann::json runs = nlohmann::json::array();
  std::vector<double> rates, features_ms, odometry_ms, adjustment_ms;
  for (int repetition = 0; repetition < options.repetitions; ++repetition) {
    SlamTracking tracking(loaded, options.tracking);
    double features_s = 0, odometry_s = 0, adjustment_s = 0;
    int lost = 0;
    for (size_t k = 0; k < frames; ++k) {
      const SlamTracking::Step step = tracking.track(k, images[k].first, images[k].second);
      features_s += step.features_s;
      odometry_s += step.odometry_s;
      if (step.tracked.adjustment) adjustment_s += step.tracked.adjustment->seconds;
      if (step.tracked.status == TrackingStatus::kLost) ++lost;
      progress.advance();
    }
    const double total_s = features_s + odometry_s;
    rates.push_back(frames / total_s);
    features_ms.push_back(1000 * features_s / frames);
    odometry_ms.push_back(1000 * (odometry_s - adjustment_s) / frames);
    adjustment_ms.push_back(1000 * adjustment_s / frames);
    runs.push_back({{"tracking_frames_per_second", rates.back()},
                    {"features_ms_per_frame", features_ms.back()},
                    {"odometry_ms_per_frame", odometry_ms.back()},
                    {"bundle_adjustment_ms_per_frame", adjustment_ms.back()},
                    {"frames_lost", lost}});
  }
  progress.finish();
  const ImageSize& size = loaded.rig.left.imageSize();
  const nlohmann::json report = {
      {"benchmark", "slam"},
      {"dive", options.dive},
      {"frames", frames},
      {"image_width", size.width},
      {"image_height", size.height},
      {"model", slamModelName(options.tracking.model)},
      {"backend", slamBackendName(options.tracking.backend)},
      {"window_keyframes", options.tracking.odometry.window.keyframes},
      {"threads", omp_get_max_threads()},
      {"simd_doubles", kLanes},
      {"decode_ms_per_frame", 1000 * decode_s / frames},
      {"tracking_frames_per_second_median", median(rates)},
      {"features_ms_per_frame_median", median(features_ms)},
      {"odometry_ms_per_frame_median", median(odometry_ms)},
      {"bundle_adjustment_ms_per_frame_median", median(adjustment_ms)},
      {"peak_resident_bytes", peakResidentBytes()},
      {"runs", runs}};
  if (!options.json.empty()) writeFileAtomically(options.json, report.dump(2) + "\n", ExistingFile::kKeep);
  std::printf("%s\n", report.dump(2).c_str());
}

}  // namespace

void addBenchSlamCommand(CLI::App& bench) {
  auto o = std::make_shared<BenchSlamOptions>();
  CLI::App* command = bench.add_subcommand(
      "slam",
      "how fast hullmap slam's tracking runs: the first --frames frames of a dive decoded into memory, then "
      "tracked from scratch --repetitions times (stereo features, then the back end: visual odometry and local "
      "bundle adjustment timed apart, or the EKF as odometry). Prints JSON: tracking_frames_per_second_median and the milliseconds per frame of "
      "each part (the issue's target: 15 frames per second at 1024 x 768 on 2 cores).\n\n"
      "Example:\n  hullmap bench slam --dive demo-dive --frames 60 --repetitions 3\n"
      "  hullmap bench slam --dive demo-dive --frames 60 --backend ekf");
  command->add_option("--dive", o->dive, "the dive whose first frames are tracked")->required()->check(CLI::ExistingDirectory);
  command->add_option("--frames", o->frames, "frames tracked per repetition")->capture_default_str()->check(CLI::Range(2, 100000));
  command->add_option("--repetitions", o->repetitions, "times the frames are tracked")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  addSlamTrackingOptions(*command, o->tracking);
  command->add_option("--json", o->json, "also write the report here (must not exist)");
  command->callback([o] { runSlamBenchmark(*o); });
}

}  // namespace hullmap::cli
