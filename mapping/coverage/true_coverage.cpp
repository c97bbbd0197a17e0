// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/true_coverage.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>

#include "core/progress.h"
#include "dataset/depth_map_file.h"
#include "dataset/dive.h"

namespace hullmap {
namespace {

// Whether a true depth map shows the point at `z` where it projects.
bool depthShows(const cv::Mat1f& depth, const Eigen::Vector2d& pixel, double z) {
  const double tolerance = std::max(0.002, 0.005 * z);
  const int u0 = static_cast<int>(std::floor(pixel.x())), v0 = static_cast<int>(std::floor(pixel.y()));
  for (int v = v0; v <= v0 + 1; ++v) {
    for (int u = u0; u <= u0 + 1; ++u) {
      if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) continue;
      const float d = depth(v, u);
      if (std::isfinite(d) && d > 0 && std::abs(d - z) <= tolerance) return true;
    }
  }
  return false;
}

}  // namespace

TrueCoverage trueCoverage(const TriangleMesh& truth, const std::vector<double>& face_area_m2,
                          const std::vector<FrameView>& views, const std::string& depth_folder, long samples) {
  TrueCoverage result;
  result.samples = samples;
  std::vector<double> cumulative(face_area_m2.size());
  std::partial_sum(face_area_m2.begin(), face_area_m2.end(), cumulative.begin(),
                   [](double sum, double area) { return sum + std::abs(area); });
  result.area_m2 = cumulative.empty() ? 0 : cumulative.back();
  std::mt19937_64 random(20261225);
  std::uniform_real_distribution<double> uniform(0, 1);
  result.points.reserve(samples);
  for (long i = 0; i < samples; ++i) {
    const size_t f = std::upper_bound(cumulative.begin(), cumulative.end(), uniform(random) * result.area_m2) -
                     cumulative.begin();
    const auto& [a, b, c] = truth.faces[std::min(f, truth.faces.size() - 1)];
    double r1 = uniform(random), r2 = uniform(random);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;  // uniform over the triangle
    result.points.push_back(truth.positions[a] + static_cast<float>(r1) * (truth.positions[b] - truth.positions[a]) +
                            static_cast<float>(r2) * (truth.positions[c] - truth.positions[a]));
  }
  result.views_of_point.assign(samples, 0);
  Progress progress("eval coverage: true depth maps", static_cast<long>(views.size()));
  for (const FrameView& view : views) {
    const std::string stem = (view.left ? "left_" : "right_") + frameFileStem(view.frame);
    const cv::Mat1f depth = readDepthMapFile((std::filesystem::path(depth_folder) / (stem + ".tiff")).string(),
                                             view.camera->imageSize().width, view.camera->imageSize().height);
    // The box the view's true surface points fill, to spare projecting
    // the samples far outside it.
    Eigen::Vector3d low(INFINITY, INFINITY, INFINITY), high(-INFINITY, -INFINITY, -INFINITY);
    for (int v = 0; v < depth.rows; v += 4) {
      for (int u = 0; u < depth.cols; u += 4) {
        const float d = depth(v, u);
        if (!(std::isfinite(d) && d > 0)) continue;
        const std::optional<Ray> ray = view.camera->backproject(Eigen::Vector2d(u, v), Channel::kGreen);
        const std::optional<Eigen::Vector3d> point = ray ? ray->pointAtZ(d) : std::nullopt;
        if (!point) continue;
        const Eigen::Vector3d world = view.world_from_camera * *point;
        low = low.cwiseMin(world);
        high = high.cwiseMax(world);
      }
    }
    const Eigen::Vector3d margin = Eigen::Vector3d::Constant(0.02);
    low -= margin;
    high += margin;
#pragma omp parallel for schedule(static)
    for (long i = 0; i < samples; ++i) {
      const Eigen::Vector3d world = result.points[i].cast<double>();
      if ((world.array() < low.array()).any() || (world.array() > high.array()).any()) continue;
      const Eigen::Vector3d in_camera = view.camera_from_world * world;
      const std::optional<Eigen::Vector2d> pixel = view.camera->project(in_camera, Channel::kGreen);
      if (pixel && depthShows(depth, *pixel, in_camera.z())) ++result.views_of_point[i];
    }
    progress.advance();
  }
  progress.finish();
  long seen = 0, seen_twice = 0;
  for (const int count : result.views_of_point) {
    seen += count >= 1;
    seen_twice += count >= 2;
  }
  const double fraction = samples > 0 ? static_cast<double>(seen) / samples : 0;
  result.area_seen_m2 = fraction * result.area_m2;
  result.area_seen_2_views_m2 = samples > 0 ? result.area_m2 * seen_twice / samples : 0;
  result.area_seen_standard_error_m2 = samples > 0 ? result.area_m2 * std::sqrt(fraction * (1 - fraction) / samples) : 0;
  return result;
}

}  // namespace hullmap
