// SPDX-License-Identifier: GPL-3.0-or-later
#include "bench_projection.h"

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>

#include "bench_mesh.h"
#include "bench_render.h"
#include "bench_slam.h"
#include "bench_stereo.h"
#include "camera/batch_projection.h"
#include "camera/gauss_newton_projection.h"
#include "commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "rig/default_rig.h"

namespace hullmap::cli {
namespace {

struct Sample {
  Eigen::Vector3d point;
  Eigen::Vector2d pixel;  // where the point must project
};

std::vector<Sample> makeSamples(const RefractiveCamera& camera, long count) {
  std::mt19937_64 random(20241214);
  std::uniform_real_distribution<double> u(-0.5, camera.imageSize().width - 0.5);
  std::uniform_real_distribution<double> v(-0.5, camera.imageSize().height - 0.5);
  std::uniform_real_distribution<double> depth(0.3, 3.0);
  std::vector<Sample> samples;
  samples.reserve(count);
  while (static_cast<long>(samples.size()) < count) {
    const Eigen::Vector2d pixel(u(random), v(random));
    const std::optional<Ray> ray = camera.backproject(pixel, Channel::kGreen);
    if (!ray) continue;
    if (const std::optional<Eigen::Vector3d> point = ray->pointAtZ(depth(random))) {
      samples.push_back({*point, pixel});
    }
  }
  return samples;
}

// Time per call of `project` over the first `count` samples, nanoseconds.
template <typename Project>
double timePass(const std::vector<Sample>& samples, size_t count, Project project) {
  double sink = 0;
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0; i < count; ++i) {
    const std::optional<Eigen::Vector2d> pixel = project(samples[i].point);
    sink += pixel ? pixel->x() : 0.0;
  }
  const auto stop = std::chrono::steady_clock::now();
  if (sink == 1.25) std::fputs("", stderr);  // keeps the timed work from being optimised away
  return std::chrono::duration<double, std::nano>(stop - start).count() / count;
}

// The largest distance from the expected pixel. A projection that fails
// counts as an infinite error: every sample is visible by construction.
template <typename Project>
double maxError(const std::vector<Sample>& samples, size_t count, Project project) {
  double worst = 0;
  for (size_t i = 0; i < count; ++i) {
    const std::optional<Eigen::Vector2d> pixel = project(samples[i].point);
    worst = std::max(worst, pixel ? (*pixel - samples[i].pixel).norm() : INFINITY);
  }
  return worst;
}

}  // namespace

ProjectionBenchmark benchmarkProjection(long points, int repetitions) {
  const StereoRig rig = defaultRig();
  const RefractiveCamera& camera = rig.left;
  const std::vector<Sample> samples = makeSamples(camera, points);
  // Gauss-Newton costs about 1000 times more per point: a tenth of the
  // points still gives a stable time.
  const size_t gauss_newton_count = std::min(samples.size(), std::max<size_t>(1000, samples.size() / 10));
  Progress progress("bench projection", repetitions + 1);

  ProjectionBenchmark result;
  result.points = static_cast<long>(samples.size());
  const Channel green = Channel::kGreen;
  auto refractive = [&](const Eigen::Vector3d& point) { return camera.project(point, green); };
  auto gauss_newton = [&](const Eigen::Vector3d& point) {
    return projectByGaussNewton(camera, point, green);
  };
  // The floor: the in-air lens alone as a pinhole, with the same checks a
  // camera model makes (in front, inside the image). Its round trip goes
  // through its own back projection.
  const Lens& lens = camera.lens();
  auto pinhole = [&](const Eigen::Vector3d& point) -> std::optional<Eigen::Vector2d> {
    const std::optional<Eigen::Vector2d> pixel = lens.projectDirection(point);
    if (!pixel || !lens.imageSize().contains(pixel->x(), pixel->y())) return std::nullopt;
    return pixel;
  };
  std::vector<Sample> pinhole_samples = samples;
  for (Sample& s : pinhole_samples) {
    s.point = *lens.backprojectToDirection(s.pixel) * s.point.norm();
  }

  // The schemes take turns in every repetition, so that a slow spell of the
  // machine hits them alike; the best pass of each counts.
  result.refractive_ns = result.pinhole_ns = result.gauss_newton_ns = INFINITY;
  for (int repetition = 0; repetition < repetitions; ++repetition) {
    result.refractive_ns = std::min(result.refractive_ns, timePass(samples, samples.size(), refractive));
    result.pinhole_ns =
        std::min(result.pinhole_ns, timePass(pinhole_samples, pinhole_samples.size(), pinhole));
    result.gauss_newton_ns =
        std::min(result.gauss_newton_ns, timePass(samples, gauss_newton_count, gauss_newton));
    progress.advance();
  }
  result.refractive_max_error_px = maxError(samples, samples.size(), refractive);
  result.pinhole_max_error_px = maxError(pinhole_samples, pinhole_samples.size(), pinhole);
  result.gauss_newton_max_error_px = maxError(samples, gauss_newton_count, gauss_newton);

  std::vector<Eigen::Vector3d> points_only;
  points_only.reserve(samples.size());
  for (const Sample& s : samples) points_only.push_back(s.point);
  double best_seconds = INFINITY;
  for (int repetition = 0; repetition < std::max(3, repetitions); ++repetition) {
    const auto start = std::chrono::steady_clock::now();
    const BatchProjection batch = projectBatch(camera, points_only, green);
    const auto stop = std::chrono::steady_clock::now();
    best_seconds = std::min(best_seconds, std::chrono::duration<double>(stop - start).count());
  }
  progress.finish();
  result.batch_points_per_s = points_only.size() / best_seconds;
  result.threads = omp_get_max_threads();
  return result;
}

std::string toJson(const ProjectionBenchmark& r) {
  nlohmann::json document{{"benchmark", "projection"},
                          {"rig", "default"},
                          {"camera", "left"},
                          {"channel", "green"},
                          {"points", r.points},
                          {"refractive_ns", r.refractive_ns},
                          {"pinhole_ns", r.pinhole_ns},
                          {"gauss_newton_ns", r.gauss_newton_ns},
                          {"speedup_vs_gauss_newton", r.gauss_newton_ns / r.refractive_ns},
                          {"slowdown_vs_pinhole", r.refractive_ns / r.pinhole_ns},
                          {"refractive_max_error_px", r.refractive_max_error_px},
                          {"pinhole_max_error_px", r.pinhole_max_error_px},
                          {"gauss_newton_max_error_px", r.gauss_newton_max_error_px},
                          {"batch_points_per_s", r.batch_points_per_s},
                          {"batch_threads", r.threads}};
  return document.dump(2);
}

void addBenchCommands(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "measure speed and exactness");
  bench->require_subcommand(1);
  struct Options {
    long points = 200000;
    int repetitions = 7;
  };
  auto options = std::make_shared<Options>();
  CLI::App* projection = bench->add_subcommand(
      "projection",
      "forward projection: this model against a plain pinhole (the floor) and Refractive "
      "COLMAP's Gauss-Newton scheme, on the default rig; prints one JSON object.\n\n"
      "Example:\n  hullmap bench projection --points 200000");
  projection->add_option("--points", options->points, "points over the water field of view")
      ->check(CLI::Range(1000L, 100000000L))
      ->capture_default_str();
  projection->add_option("--repetitions", options->repetitions, "timed passes; the best counts")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  projection->callback([options] {
    std::cout << toJson(benchmarkProjection(options->points, options->repetitions)) << std::endl;
  });
  addBenchRenderCommand(*bench);
  addBenchStereoCommand(*bench);
  addBenchMeshCommand(*bench);
  addBenchSlamCommand(*bench);
}

}  // namespace hullmap::cli
