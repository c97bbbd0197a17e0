// SPDX-License-Identifier: GPL-3.0-or-later
#include "reconstruction/point_smoothing.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "reconstruction/neighbour_grid.h"

namespace hullmap {
namespace {

// A quadric needs 6 points; fewer neighbours than that leave a point as it is.
constexpr int kQuadricTerms = 6;

// The point `query` moved onto the quadric height field fitted in least
// squares to `neighbourhood` (the query among them), in the frame of the
// neighbourhood's principal axes: the jet fit of Cazals and Pouget (2005)
// at degree 2, as CGAL's jet_smooth_point_set does, solved by the normal
// equations in coordinates scaled to the neighbourhood's radius (so their
// powers stay of one size). The point stays where the fit is degenerate
// (every neighbour on one line).
Eigen::Vector3f ontoFittedQuadric(const Eigen::Vector3f& query, const std::vector<Eigen::Vector3f>& points,
                                  const std::vector<NeighbourGrid::Neighbour>& neighbourhood) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& [squared_distance, index] : neighbourhood) centroid += points[index].cast<double>();
  centroid /= static_cast<double>(neighbourhood.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  double radius = 0;
  const Eigen::Vector3d origin = query.cast<double>();
  for (const auto& [squared_distance, index] : neighbourhood) {
    const Eigen::Vector3d offset = points[index].cast<double>() - centroid;
    scatter.noalias() += offset * offset.transpose();
    radius = std::max(radius, (points[index].cast<double>() - origin).norm());
  }
  if (!(radius > 0)) return query;
  // Eigenvalues ascending: the normal is the axis of least spread.
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes;
  axes.computeDirect(scatter);
  const Eigen::Vector3d normal = axes.eigenvectors().col(0);
  const Eigen::Vector3d first = axes.eigenvectors().col(2), second = axes.eigenvectors().col(1);

  // z = a0 + a1 x + a2 y + a3 x^2 + a4 x y + a5 y^2 about the query; the
  // moved point is the surface's height above it, a0.
  Eigen::Matrix<double, kQuadricTerms, kQuadricTerms> normal_matrix =
      Eigen::Matrix<double, kQuadricTerms, kQuadricTerms>::Zero();
  Eigen::Matrix<double, kQuadricTerms, 1> right_side = Eigen::Matrix<double, kQuadricTerms, 1>::Zero();
  for (const auto& [squared_distance, index] : neighbourhood) {
    const Eigen::Vector3d offset = points[index].cast<double>() - origin;
    const double x = offset.dot(first) / radius, y = offset.dot(second) / radius, z = offset.dot(normal);
    const Eigen::Matrix<double, kQuadricTerms, 1> terms(1, x, y, x * x, x * y, y * y);
    normal_matrix.selfadjointView<Eigen::Lower>().rankUpdate(terms);
    right_side.noalias() += z * terms;
  }
  const Eigen::LDLT<Eigen::Matrix<double, kQuadricTerms, kQuadricTerms>> solver(
      normal_matrix.selfadjointView<Eigen::Lower>());
  // A pivot this small against the largest means the heights fix no quadric.
  const double largest_pivot = solver.vectorD().cwiseAbs().maxCoeff();
  if (solver.info() != Eigen::Success || !(solver.vectorD().cwiseAbs().minCoeff() > 1e-12 * largest_pivot)) {
    return query;
  }
  const double height = solver.solve(right_side)(0);
  if (!std::isfinite(height)) return query;
  return (origin + height * normal).cast<float>();
}

}  // namespace

std::vector<Eigen::Vector3f> jetSmoothed(const std::vector<Eigen::Vector3f>& points, int neighbours) {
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
      moved[i] = ontoFittedQuadric(points[i], points, neighbourhood);
    }
  }
  return moved;
}

}  // namespace hullmap
