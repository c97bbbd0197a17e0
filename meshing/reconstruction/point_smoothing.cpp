// SPDX-License-Identifier: GPL-3.0-or-later
#include "reconstruction/point_smoothing.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <optional>

#include "core/neighbour_grid.h"

namespace hullmap {
namespace {

// A quadric needs 6 points; fewer neighbours than that leave a point as it is.
constexpr int kQuadricTerms = 6;

struct QuadricFit {
  Eigen::Vector3f moved;  // the query on the fitted quadric
  double rms_residual_m;  // how far the neighbours lie off it, root mean square
};

// The point `query` moved onto the quadric height field fitted in least
// squares to the first `count` of `neighbourhood` (the query among them),
// in the frame of their principal axes: the jet fit of Cazals and Pouget
// (2005) at degree 2, as CGAL's jet_smooth_point_set does, solved by the
// normal equations in coordinates scaled to the neighbourhood's radius (so
// their powers stay of one size). Nothing where the fit is degenerate
// (every neighbour on one line).
std::optional<QuadricFit> fitQuadric(const Eigen::Vector3f& query, const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<NeighbourGrid::Neighbour>& neighbourhood, size_t count) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < count; ++k) centroid += points[neighbourhood[k].second].cast<double>();
  centroid /= static_cast<double>(count);
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double radius = 0;
  const Eigen::Vector3d origin = query.cast<double>();
  for (size_t k = 0; k < count; ++k) {
    const Eigen::Vector3d point = points[neighbourhood[k].second].cast<double>();
    scatter.noalias() += (point - centroid) * (point - centroid).transpose();
    radius = std::max(radius, (point - origin).norm());
  }
  if (!(radius > 0)) return std::nullopt;
  // Eigenvalues ascending: the normal is the axis of least spread.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes;
  axes.computeDirect(scatter);
  const Eigen::Vector3d normal = axes.eigenvectors().col(0);
  const Eigen::Vector3d first = axes.eigenvectors().col(2), second = axes.eigenvectors().col(1);

  // z = a0 + a1 x + a2 y + a3 x^2 + a4 x y + a5 y^2 about the query; the
  // moved point is the surface's height above it, a0.
  using Terms = Eigen::Matrix<double, kQuadricTerms, 1>;
  Eigen::Matrix<double, kQuadricTerms, kQuadricTerms> normal_matrix =
      Eigen::Matrix<double, kQuadricTerms, kQuadricTerms>::Zero();
  Terms right_side = Terms::Zero();
  double squared_heights = 0;
  for (size_t k = 0; k < count; ++k) {
    const Eigen::Vector3d offset = points[neighbourhood[k].second].cast<double>() - origin;
    const double x = offset.dot(first) / radius, y = offset.dot(second) / radius, z = offset.dot(normal);
    const Terms terms(1, x, y, x * x, x * y, y * y);
    normal_matrix.selfadjointView<Eigen::Lower>().rankUpdate(terms);
    right_side.noalias() += z * terms;
    squared_heights += z * z;
  }
  const Eigen::LDLT<Eigen::Matrix<double, kQuadricTerms, kQuadricTerms>> solver(
      normal_matrix.selfadjointView<Eigen::Lower>());
  // A pivot this small against the largest means the heights fix no quadric.
  const double largest_pivot = solver.vectorD().cwiseAbs().maxCoeff();
  if (solver.info() != Eigen::Success || !(solver.vectorD().cwiseAbs().minCoeff() > 1e-12 * largest_pivot)) {
    return std::nullopt;
  }
  const Terms quadric = solver.solve(right_side);
  if (!quadric.allFinite()) return std::nullopt;
  // The residuals' squares without a second pass: at the least-squares
  // solution (N a = b) the sum of (z - t.a)^2 is sum z^2 - a.b.
  const double squared_residuals = std::max(0.0, squared_heights - quadric.dot(right_side));
  return QuadricFit{(origin + quadric(0) * normal).cast<float>(), std::sqrt(squared_residuals / count)};
}

// The fit over the largest neighbourhood, halved as long as the quadric
// leaves its neighbours more than `max_residual_m` off (rms) and 6 times
// the quadric's terms remain: a plate keeps the whole neighbourhood's
// averaging, a grating's bar or a weld's edge, which no quadric over
// 4 cm follows, the neighbourhood that still fits it.
Eigen::Vector3f smoothedPoint(const Eigen::Vector3f& query, const std::vector<Eigen::Vector3f>& points,
                              std::vector<NeighbourGrid::Neighbour>& neighbourhood, double max_residual_m) {
  std::optional<QuadricFit> fit = fitQuadric(query, points, neighbourhood, neighbourhood.size());
  if (!(max_residual_m > 0 && fit && fit->rms_residual_m > max_residual_m)) return fit ? fit->moved : query;
  // Nearest first, ties by index (pairs of squared distance and index sort
  // so), so that the halves do not depend on the grid's order; sorted only
  // for the points whose whole neighbourhood does not fit.
  std::sort(neighbourhood.begin(), neighbourhood.end());
  for (size_t count = neighbourhood.size() / 2;
       fit->rms_residual_m > max_residual_m && count >= 6 * kQuadricTerms; count /= 2) {
    const std::optional<QuadricFit> smaller = fitQuadric(query, points, neighbourhood, count);
    if (!smaller) break;  // a degenerate half: the larger fit stands
    fit = smaller;
  }
  return fit->moved;
}

}  // namespace

std::vector<Eigen::Vector3f> jetSmoothed(const std::vector<Eigen::Vector3f>& points, int neighbours,
                                         double max_residual_m) {
  if (neighbours <= 0) return points;
  neighbours = std::max(neighbours, kQuadricTerms);  // as jet_smooth_point_set takes at least 6
  if (static_cast<int>(points.size()) <= neighbours) return points;
  const NeighbourGrid grid(points, neighbours);
  std::vector<Eigen::Vector3f> moved(points.size());
  // Each point from the points as they were: the result does not depend
  // on the threads or their schedule.
#pragma omp parallel
  {
    std::vector<NeighbourGrid::Neighbour> neighbourhood;
#pragma omp for schedule(static)
    for (long i = 0; i < static_cast<long>(points.size()); ++i) {
      grid.nearest(points[i], neighbours, neighbourhood);
      moved[i] = smoothedPoint(points[i], points, neighbourhood, max_residual_m);
    }
  }
  return moved;
}

}  // namespace hullmap
