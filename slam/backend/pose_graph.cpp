// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/pose_graph.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace hullmap {
namespace {

// The whitened error of one edge: the measured pose of `to` in `from`'s
// frame against the present poses' (translation in `from`'s frame; the
// rotation error as twice the vector part of the error quaternion, which
// is the rotation vector to first order).
struct RelativePoseError {
  explicit RelativePoseError(const PoseGraphEdge& edge)
      : measured_rotation(edge.from_T_to.rotation.conjugate()),
        measured_translation(edge.from_T_to.translation),
        inverse_sigma_m(1 / edge.sigma_m),
        inverse_sigma_rad(1 / edge.sigma_rad) {}

  template <typename T>
  bool operator()(const T* from_rotation, const T* from_translation, const T* to_rotation, const T* to_translation,
                  T* residuals) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_from(from_rotation), q_to(to_rotation);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_from(from_translation), t_to(to_translation);
    const Eigen::Quaternion<T> from_rotation_inverse = q_from.conjugate();
    const Eigen::Matrix<T, 3, 1> translation = from_rotation_inverse * (t_to - t_from);
    const Eigen::Quaternion<T> rotation_error = measured_rotation.cast<T>() * (from_rotation_inverse * q_to);
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residuals);
    r.template head<3>() = (translation - measured_translation.cast<T>()) * T(inverse_sigma_m);
    // The shorter way round: q and -q are the same rotation.
    const T sign = rotation_error.w() < T(0) ? T(-1) : T(1);
    r.template tail<3>() = rotation_error.vec() * (T(2) * sign * T(inverse_sigma_rad));
    return true;
  }

  Eigen::Quaterniond measured_rotation;  // its inverse
  Eigen::Vector3d measured_translation;
  double inverse_sigma_m, inverse_sigma_rad;
};

// One solve of the graph from the present poses, over the edges kept.
void solve(std::vector<Eigen::Quaterniond>& rotations, std::vector<Eigen::Vector3d>& translations,
           const std::vector<PoseGraphEdge>& edges, const std::vector<bool>& kept, size_t fixed,
           ceres::Solver::Summary& report) {
  ceres::Problem problem;
  for (size_t e = 0; e < edges.size(); ++e) {
    if (!kept[e]) continue;
    const PoseGraphEdge& edge = edges[e];
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseError, 6, 4, 3, 4, 3>(new RelativePoseError(edge));
    const size_t a = static_cast<size_t>(edge.from), b = static_cast<size_t>(edge.to);
    problem.AddResidualBlock(cost, nullptr, rotations[a].coeffs().data(), translations[a].data(),
                             rotations[b].coeffs().data(), translations[b].data());
  }
  for (auto& rotation : rotations) {
    if (problem.HasParameterBlock(rotation.coeffs().data())) {
      problem.SetManifold(rotation.coeffs().data(), new ceres::EigenQuaternionManifold);
    }
  }
  if (problem.HasParameterBlock(rotations[fixed].coeffs().data())) {
    problem.SetParameterBlockConstant(rotations[fixed].coeffs().data());
    problem.SetParameterBlockConstant(translations[fixed].data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;  // a chain with a few cross links: very sparse
  options.max_num_iterations = 50;
  options.num_threads = 2;
  ceres::Solve(options, &problem, &report);
}

// The length of an edge's whitened error at the present poses.
double whitenedError(const PoseGraphEdge& edge, const std::vector<Eigen::Quaterniond>& rotations,
                     const std::vector<Eigen::Vector3d>& translations) {
  const size_t a = static_cast<size_t>(edge.from), b = static_cast<size_t>(edge.to);
  Eigen::Matrix<double, 6, 1> residual;
  const RelativePoseError error(edge);
  error(rotations[a].coeffs().data(), translations[a].data(), rotations[b].coeffs().data(), translations[b].data(),
        residual.data());
  return residual.norm();
}

}  // namespace

PoseGraphSummary optimisePoseGraph(std::vector<RigidTransform>& world_from_camera,
                                   const std::vector<PoseGraphEdge>& edges, int fixed) {
  const auto start = std::chrono::steady_clock::now();
  PoseGraphSummary summary;
  if (world_from_camera.empty() || edges.empty()) return summary;
  // Eigen's quaternion storage: x, y, z, w.
  std::vector<Eigen::Quaterniond> rotations, start_rotations;
  std::vector<Eigen::Vector3d> translations;
  for (const RigidTransform& pose : world_from_camera) {
    rotations.push_back(pose.rotation.normalized());
    translations.push_back(pose.translation);
  }
  start_rotations = rotations;
  const std::vector<Eigen::Vector3d> start_translations = translations;
  std::vector<bool> kept(edges.size(), true);
  ceres::Solver::Summary report;
  solve(rotations, translations, edges, kept, static_cast<size_t>(fixed), report);
  summary.cost_before = report.initial_cost;
  // A wrong loop closure stands out once the right ones have had their
  // say: its error, whitened, lies far beyond theirs and beyond what six
  // normal errors reach (the square root of chi-square's 99.9 % point with
  // 6 degrees of freedom, 22.46). The worst such is dropped and the graph
  // solved again from the start, until none stands out (its pull pushes
  // the right closures near it off too, so one at a time).
  for (;;) {
    std::vector<std::pair<double, size_t>> errors;
    for (size_t e = 0; e < edges.size(); ++e) {
      if (kept[e] && edges[e].rejectable) errors.emplace_back(whitenedError(edges[e], rotations, translations), e);
    }
    if (errors.empty()) break;
    std::vector<std::pair<double, size_t>> sorted = errors;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double bound = std::max(std::sqrt(22.46), 5 * sorted[sorted.size() / 2].first);
    const auto worst = std::max_element(errors.begin(), errors.end());
    if (worst->first <= bound) break;
    kept[worst->second] = false;
    ++summary.rejected;
    summary.rejected_edges.push_back(worst->second);
    rotations = start_rotations;
    translations = start_translations;
    solve(rotations, translations, edges, kept, static_cast<size_t>(fixed), report);
  }
  summary.edges = static_cast<int>(std::count(kept.begin(), kept.end(), true));
  summary.cost_after = report.final_cost;
  summary.converged = report.termination_type == ceres::CONVERGENCE;
  for (size_t k = 0; k < world_from_camera.size(); ++k) {
    world_from_camera[k].rotation = rotations[k].normalized();
    world_from_camera[k].translation = translations[k];
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace hullmap
