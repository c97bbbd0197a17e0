// SPDX-License-Identifier: GPL-3.0-or-later
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_check.h"
#include "dataset/trajectory.h"
#include "dataset/triangle_mesh.h"
#include "evaluation/mesh_evaluation.h"
#include "evaluation/seen_surface.h"
#include "heat_map.h"
#include "number_checks.h"

namespace hullmap::cli {
namespace {

struct EvalMeshOptions {
  std::string truth, estimate, error_map;
  std::string seen_by, poses, rig = "default";
  int min_frames = 2;
  MeshEvaluationOptions evaluation;
};

std::string millimetres(double metres) {
  return std::to_string(static_cast<int>(std::lround(metres * 1000))) + "mm";
}

nlohmann::json recallJson(const RecallFigures& figures) {
  nlohmann::json json = {{"completeness_mean_m", figures.completeness_mean_m},
                         {"completeness_median_m", figures.completeness_median_m},
                         {"area_m2", figures.area_m2}};
  for (size_t t = 0; t < kEvaluationThresholdsM.size(); ++t) {
    json["recall_" + millimetres(kEvaluationThresholdsM[t])] = figures.recall[t];
    json["f_score_" + millimetres(kEvaluationThresholdsM[t])] = figures.f_score[t];
  }
  return json;
}

// The estimate's faces seen from straight above their mean plane (the
// plane of its two largest principal axes: for a hull side or bottom, the
// plate itself), each 2 mm cell coloured by the mean error of the faces
// that cover its centre there (a face smaller than a cell: the cell of its
// centre), so that a decimated plate's large triangles fill their area.
void writeErrorMap(const std::string& path, const TriangleMesh& mesh, const std::vector<float>& face_error_m) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : mesh.positions) centre += p.cast<double>();
  centre /= static_cast<double>(mesh.positions.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : mesh.positions) {
    const Eigen::Vector3d d = p.cast<double>() - centre;
    covariance += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  const Eigen::Vector3d across = solver.eigenvectors().col(2), down = solver.eigenvectors().col(1);
  constexpr double kCellM = 0.002;
  std::vector<Eigen::Vector2d> at(mesh.positions.size());
  double u_min = INFINITY, u_max = -INFINITY, v_min = INFINITY, v_max = -INFINITY;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Eigen::Vector3d d = mesh.positions[v].cast<double>() - centre;
    at[v] = {d.dot(across), d.dot(down)};
    u_min = std::min(u_min, at[v].x()), u_max = std::max(u_max, at[v].x());
    v_min = std::min(v_min, at[v].y()), v_max = std::max(v_max, at[v].y());
  }
  ImageField field;
  field.columns = std::min(4096, static_cast<int>((u_max - u_min) / kCellM) + 1);
  field.rows = std::min(4096, static_cast<int>((v_max - v_min) / kCellM) + 1);
  std::vector<double> sum(static_cast<size_t>(field.columns) * field.rows, 0);
  std::vector<int> count(sum.size(), 0);
  const auto cellOf = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2i(std::clamp(static_cast<int>((p.x() - u_min) / kCellM), 0, field.columns - 1),
                           std::clamp(static_cast<int>((p.y() - v_min) / kCellM), 0, field.rows - 1));
  };
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!std::isfinite(face_error_m[f])) continue;
    const double error_mm = face_error_m[f] * 1000;
    const Eigen::Vector2d &a = at[mesh.faces[f][0]], &b = at[mesh.faces[f][1]], &c = at[mesh.faces[f][2]];
    const Eigen::Vector2i low = cellOf(a.cwiseMin(b).cwiseMin(c)), high = cellOf(a.cwiseMax(b).cwiseMax(c));
    // Twice the signed area, and the same for each cell centre's sub-triangles.
    const auto cross = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
      return (q - p).x() * (r - p).y() - (q - p).y() * (r - p).x();
    };
    const double area = cross(a, b, c);
    bool covered = false;
    for (int y = low.y(); area != 0 && y <= high.y(); ++y) {
      for (int x = low.x(); x <= high.x(); ++x) {
        const Eigen::Vector2d p(u_min + (x + 0.5) * kCellM, v_min + (y + 0.5) * kCellM);
        const double wa = cross(b, c, p) / area, wb = cross(c, a, p) / area, wc = cross(a, b, p) / area;
        if (wa < 0 || wb < 0 || wc < 0) continue;
        sum[static_cast<size_t>(y) * field.columns + x] += error_mm;
        ++count[static_cast<size_t>(y) * field.columns + x];
        covered = true;
      }
    }
    if (!covered) {
      const Eigen::Vector2i cell = cellOf((a + b + c) / 3);
      sum[static_cast<size_t>(cell.y()) * field.columns + cell.x()] += error_mm;
      ++count[static_cast<size_t>(cell.y()) * field.columns + cell.x()];
    }
  }
  field.values.resize(sum.size());
  // Errors beyond 5 mm (the largest threshold) take the end colour.
  for (size_t i = 0; i < sum.size(); ++i) field.values[i] = count[i] > 0 ? std::min(5.0, sum[i] / count[i]) : NAN;
  writeHeatMapPng(path, field, "distance to the true surface, 2 mm cells, seen square to the mesh's mean plane", "mm",
                  ExistingFile::kKeep);
}

void runEvalMesh(const EvalMeshOptions& options) {
  if (!options.error_map.empty()) checkNewFile(options.error_map);
  if (options.seen_by.empty() != options.poses.empty()) {
    throw InputError("eval mesh: --seen-by and --poses go together (the true depth maps and the poses they were taken from)");
  }
  const TriangleMesh truth = readTriangleMesh(options.truth);
  const TriangleMesh estimate = readTriangleMesh(options.estimate, false);
  if (estimate.positions.empty()) throw InputError(options.estimate + ": no points");
  if (!options.error_map.empty() && estimate.faces.empty()) {
    throw InputError(options.estimate + ": a cloud without faces has no faces to map (leave out --error-map)");
  }
  std::vector<bool> region;
  if (!options.seen_by.empty()) {
    const std::vector<StampedPose> stamped = parseTum(readFile(options.poses), options.poses);
    std::vector<RigidTransform> poses;
    for (const StampedPose& pose : stamped) poses.push_back(pose.world_from_camera);
    const LoadedRig rig = loadRigAndWarn(options.rig);
    region = facesSeenByFrames(truth, options.seen_by, poses, rig.rig.left, options.min_frames);
  }
  const MeshEvaluation evaluation = evaluateMesh(truth, region, estimate, options.evaluation);
  nlohmann::json report = {{"ground_truth", options.truth},
                           {"estimate", options.estimate},
                           {"accuracy_mean_m", evaluation.accuracy_mean_m},
                           {"accuracy_median_m", evaluation.accuracy_median_m},
                           {"estimate_samples", evaluation.estimate_samples},
                           {"truth_samples", evaluation.truth_samples}};
  for (size_t t = 0; t < kEvaluationThresholdsM.size(); ++t) {
    report["precision_" + millimetres(kEvaluationThresholdsM[t])] = evaluation.precision[t];
  }
  // The cropped figures at the top level, as Tanks and Temples reports them.
  report.update(recallJson(evaluation.cropped));
  report["cropped"] = !region.empty();
  report["uncropped"] = recallJson(evaluation.uncropped);
  if (!options.error_map.empty()) writeErrorMap(options.error_map, estimate, evaluation.face_error_m);
  std::printf("%s\n", report.dump(2).c_str());
}

}  // namespace

void addEvalMeshCommand(CLI::App& eval) {
  auto o = std::make_shared<EvalMeshOptions>();
  CLI::App* mesh = eval.add_subcommand(
      "mesh",
      "a mesh (or a cloud) against a true surface, as Tanks and Temples measures them: both sampled uniformly "
      "over their area (a cloud's points are its samples), distances taken both ways to the other's surface. "
      "Prints JSON: accuracy_mean_m and accuracy_median_m (estimate to truth), completeness_mean_m (truth to "
      "estimate), precision_Xmm, recall_Xmm and f_score_Xmm for X = 1, 2 and 5. With --seen-by and --poses the "
      "recall counts only the true surface that at least --min-frames frames' true depth maps see (the figures "
      "at the top level; those over the whole truth under \"uncropped\"). --error-map writes each face's "
      "distance to the truth as a PNG.\n\n"
      "Example:\n  hullmap eval mesh --gt demo-dive/ground_truth/hull_mesh.ply --est demo-dive/mesh/mesh.ply "
      "--seen-by demo-dive/ground_truth/depth --poses demo-dive/ground_truth/poses.tum --rig demo-dive/rig.json "
      "--error-map demo-dive/mesh/error.png");
  mesh->add_option("--gt", o->truth, "the true surface (PLY mesh; the simulator's hull_mesh.ply)")->required()->check(CLI::ExistingFile);
  mesh->add_option("--est", o->estimate, "the mesh or cloud to measure (PLY)")->required()->check(CLI::ExistingFile);
  mesh->add_option("--error-map", o->error_map, "PNG of each face's distance to the truth (must not exist)");
  mesh->add_option("--seen-by", o->seen_by, "folder of true depth maps (left_FRAME.tiff) that bound the recall")
      ->check(CLI::ExistingDirectory);
  mesh->add_option("--poses", o->poses, "TUM poses of those frames, one a frame in frame order");
  mesh->add_option("--rig", o->rig, "the rig that took them (file or 'default')")->capture_default_str();
  mesh->add_option("--min-frames", o->min_frames, "frames that must see a part of the truth for it to count")
      ->capture_default_str()
      ->check(finiteIn(1, 1000));
  mesh->add_option("--samples", o->evaluation.samples, "samples on each surface")
      ->capture_default_str()
      ->check(finiteIn(1000, 1e9));
  mesh->callback([o] { runEvalMesh(*o); });
}

}  // namespace hullmap::cli
