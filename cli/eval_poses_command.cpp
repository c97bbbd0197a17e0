// SPDX-License-Identifier: GPL-3.0-or-later
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_check.h"
#include "dataset/image_file.h"
#include "dataset/trajectory.h"
#include "evaluation/trajectory_evaluation.h"
#include "number_checks.h"

namespace hullmap::cli {
namespace {

struct EvalPosesOptions {
  std::string truth, estimate, plot, aligned;
  TrajectoryEvaluationOptions evaluation;
};

std::string metresText(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, metres < 1 ? "%.1f mm" : "%.2f m", metres < 1 ? metres * 1000 : metres);
  return text;
}

// Two panels: both trajectories seen square to the plane the true path
// spans most (its two largest principal axes), and the error along the
// path below.
void writeTrajectoryPlot(const std::string& path, const TrajectoryEvaluation& evaluation) {
  constexpr int kWidth = 900, kMapHeight = 620, kGraphHeight = 260, kMargin = 50;
  cv::Mat3b canvas(kMapHeight + kGraphHeight, kWidth, cv::Vec3b(255, 255, 255));
  const std::vector<Eigen::Vector3d>& truth = evaluation.truth_positions;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : truth) centre += p;
  centre /= static_cast<double>(truth.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : truth) covariance += (p - centre) * (p - centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d across = solver.eigenvectors().col(2), down = solver.eigenvectors().col(1);
  Eigen::Vector2d low(INFINITY, INFINITY), high(-INFINITY, -INFINITY);
  for (const auto* positions : {&truth, &evaluation.aligned_positions}) {
    for (const Eigen::Vector3d& p : *positions) {
      const Eigen::Vector2d q((p - centre).dot(across), (p - centre).dot(down));
      low = low.cwiseMin(q);
      high = high.cwiseMax(q);
    }
  }
  const double span = std::max({high.x() - low.x(), high.y() - low.y(), 1e-3});
  const double scale = std::min((kWidth - 2 * kMargin) / span, (kMapHeight - 2 * kMargin) / span);
  auto onMap = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d q((p - centre).dot(across) - low.x(), (p - centre).dot(down) - low.y());
    return cv::Point(static_cast<int>(kMargin + q.x() * scale), static_cast<int>(kMargin + q.y() * scale));
  };
  auto line = [&](const std::vector<Eigen::Vector3d>& positions, const cv::Scalar& colour) {
    std::vector<cv::Point> points;
    for (const Eigen::Vector3d& p : positions) points.push_back(onMap(p));
    cv::polylines(canvas, points, false, colour, 2, cv::LINE_AA);
    cv::circle(canvas, points.front(), 6, colour, 2, cv::LINE_AA);
  };
  line(truth, {0, 0, 0});
  line(evaluation.aligned_positions, {0, 0, 210});
  const auto text = [&](const std::string& words, int x, int y, const cv::Scalar& colour = {0, 0, 0}) {
    cv::putText(canvas, words, {x, y}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
  };
  text("true path (black) and the estimate aligned to it (red), seen square to the path's plane; circles: start", 10, 22);
  // A scale bar of a round length.
  const double bar_m = std::pow(10.0, std::floor(std::log10(span / 4)));
  const int bar_px = static_cast<int>(bar_m * scale);
  cv::line(canvas, {kMargin, kMapHeight - 20}, {kMargin + bar_px, kMapHeight - 20}, {0, 0, 0}, 2);
  text(metresText(bar_m), kMargin + bar_px + 8, kMapHeight - 15);

  // The error along the path.
  const int top = kMapHeight + 30, bottom = kMapHeight + kGraphHeight - 40, left = 70, right = kWidth - 20;
  const double largest = std::max(evaluation.ate_max_m, 1e-6);
  cv::rectangle(canvas, {left, top}, {right, bottom}, {160, 160, 160}, 1);
  std::vector<cv::Point> graph;
  for (size_t i = 0; i < evaluation.error_m.size(); ++i) {
    const double x = evaluation.path_m[i] / std::max(evaluation.path_length_m, 1e-9);
    graph.emplace_back(static_cast<int>(left + x * (right - left)),
                       static_cast<int>(bottom - evaluation.error_m[i] / largest * (bottom - top)));
  }
  cv::polylines(canvas, graph, false, {0, 0, 210}, 2, cv::LINE_AA);
  char caption[160];
  std::snprintf(caption, sizeof caption, "error after alignment along the true path (RMSE %s, %.3f %% of %.2f m)",
                metresText(evaluation.ate_rmse_m).c_str(), evaluation.ate_percent_of_path, evaluation.path_length_m);
  text(caption, left, top - 10);
  text(metresText(largest), 5, top + 12);
  text("0", 55, bottom);
  text("0 m", left, bottom + 20);
  text(metresText(evaluation.path_length_m), right - 60, bottom + 20);
  writeImageFile(path, canvas, ExistingFile::kKeep);
}

void runEvalPoses(const EvalPosesOptions& options) {
  if (!options.plot.empty()) checkNewFile(options.plot);
  if (!options.aligned.empty()) checkNewFile(options.aligned);
  const std::vector<StampedPose> truth = parseTum(readFile(options.truth), options.truth);
  const std::vector<StampedPose> estimate = parseTum(readFile(options.estimate), options.estimate);
  const TrajectoryEvaluation evaluation = evaluateTrajectory(truth, estimate, options.evaluation);
  nlohmann::json report = {{"ground_truth", options.truth},
                           {"estimate", options.estimate},
                           {"truth_poses", evaluation.truth_poses},
                           {"estimate_poses", evaluation.estimate_poses},
                           {"matched_poses", evaluation.error_m.size()},
                           {"path_length_m", evaluation.path_length_m},
                           {"ate_rmse_m", evaluation.ate_rmse_m},
                           {"ate_mean_m", evaluation.ate_mean_m},
                           {"ate_median_m", evaluation.ate_median_m},
                           {"ate_max_m", evaluation.ate_max_m},
                           {"ate_percent_of_path", evaluation.ate_percent_of_path},
                           {"scale", evaluation.scale}};
  nlohmann::json rpe = nlohmann::json::object();
  for (const RelativePoseError& error : evaluation.rpe) {
    char key[32];
    std::snprintf(key, sizeof key, "%gm", error.length_m);
    const bool measured = error.segments > 0;
    rpe[key] = {{"segments", error.segments},
                {"rpe_translation_percent", measured ? nlohmann::json(error.translation_percent) : nlohmann::json()},
                {"rpe_rotation_deg_per_m", measured ? nlohmann::json(error.rotation_deg_per_m) : nlohmann::json()}};
  }
  report["rpe"] = rpe;
  if (!options.plot.empty()) writeTrajectoryPlot(options.plot, evaluation);
  if (!options.aligned.empty()) {
    std::vector<StampedPose> aligned = estimate;
    for (StampedPose& pose : aligned) {
      pose.world_from_camera.translation *= evaluation.scale;
      pose.world_from_camera = evaluation.truth_from_estimate * pose.world_from_camera;
    }
    writeFileAtomically(options.aligned, trajectoryToTum(aligned));
  }
  std::printf("%s\n", report.dump(2).c_str());
}

}  // namespace

void addEvalPosesCommand(CLI::App& eval) {
  auto o = std::make_shared<EvalPosesOptions>();
  CLI::App* poses = eval.add_subcommand(
      "poses",
      "an estimated trajectory against the true one, as the TUM RGB-D and KITTI benchmarks measure them. Poses "
      "are paired by time (mutually nearest, within --max-time-difference-s); the estimate is aligned to the "
      "truth by the rigid motion that fits their positions best (Umeyama, no scale: stereo is metric). Prints "
      "JSON: ate_rmse_m (also mean, median, max), path_length_m (along the true path), ate_percent_of_path, and "
      "per length of path in rpe (1m, 2m, 5m) the mean relative pose error, rpe_translation_percent and "
      "rpe_rotation_deg_per_m (null where the path is shorter). --plot draws both paths and the error along "
      "the path. --aligned writes every estimated pose moved by that one rigid motion into the truth's frame: a "
      "model built with them can be compared with the true hull, its shape still the estimate's alone.\n\n"
      "Example:\n  hullmap eval poses --gt demo-dive/ground_truth/poses.tum --est demo-dive/slam/poses.tum "
      "--plot demo-dive/slam/poses.png");
  poses->add_option("--gt", o->truth, "the true poses (TUM)")->required()->check(CLI::ExistingFile);
  poses->add_option("--est", o->estimate, "the poses to measure (TUM)")->required()->check(CLI::ExistingFile);
  poses->add_option("--plot", o->plot, "PNG of both paths and the error along the path (must not exist)");
  poses->add_flag("--with-scale", o->evaluation.with_scale,
                  "align with a scale as well (for a monocular estimate, e.g. COLMAP's): the estimate is scaled "
                  "first by the similarity that fits best (Umeyama), reported as scale");
  poses->add_option("--aligned", o->aligned,
                    "TUM file of the estimate in the truth's frame, moved by the alignment (must not exist)");
  poses->add_option("--max-time-difference-s", o->evaluation.max_time_difference_s,
                    "largest time between paired poses")
      ->capture_default_str()
      ->check(finiteIn(0, 10));
  poses->callback([o] { runEvalPoses(*o); });
}

}  // namespace hullmap::cli
