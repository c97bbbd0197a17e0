// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/local_bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>

#include "geometry/rigid_update.h"

namespace hullmap {
namespace {

// One sighting's residual, the projected pixel minus the seen one, as a
// function of the keyframe's pose update and the landmark's world point.
// The pose is parametrised about its value at the start,
// camera_from_world = Exp(omega, v) * camera_from_world_0, so that the
// update is small and free of the angle-axis singularity; the Jacobian is
// exact: the refractive model's analytic d pixel / d point chained with the
// rigid motion's derivatives.
class RefractiveReprojection : public ceres::SizedCostFunction<2, 6, 3> {
 public:
  RefractiveReprojection(const StereoRig& rig, const RigidTransform& camera_from_world, int side,
                         const Eigen::Vector2d& seen)
      : rig_(rig), camera_from_world_(camera_from_world), side_(side), seen_(seen) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* update = parameters[0];
    const Eigen::Map<const Eigen::Vector3d> world(parameters[1]);
    const Eigen::Vector3d before = camera_from_world_ * world;
    // Rotated by the update, with its derivative in omega (Jets over omega).
    using Jet3 = ceres::Jet<double, 3>;
    const Jet3 omega[3] = {Jet3(update[0], 0), Jet3(update[1], 1), Jet3(update[2], 2)};
    const Jet3 point[3] = {Jet3(before.x()), Jet3(before.y()), Jet3(before.z())};
    Jet3 turned[3];
    ceres::AngleAxisRotatePoint(omega, point, turned);
    Eigen::Vector3d in_left;
    Eigen::Matrix3d d_left_d_omega;
    for (int i = 0; i < 3; ++i) {
      in_left[i] = turned[i].a + update[3 + i];
      d_left_d_omega.row(i) = turned[i].v.transpose();
    }
    const Eigen::Matrix3d to_side =
        side_ == 0 ? Eigen::Matrix3d::Identity() : rig_.right_from_left.rotation.toRotationMatrix();
    const std::optional<ProjectionWithJacobian> projection = rig_.camera(side_).projectWithJacobian(
        rig_.inCamera(side_, in_left), Channel::kGreen, ImageBounds::kUnbounded);
    if (!projection) return false;
    Eigen::Map<Eigen::Vector2d> residual(residuals);
    residual = projection->pixel - seen_;
    if (!jacobians) return true;
    const Eigen::Matrix<double, 2, 3> d_pixel_d_left = projection->d_pixel_d_point * to_side;
    if (jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> d_update(jacobians[0]);
      d_update.leftCols<3>() = d_pixel_d_left * d_left_d_omega;
      d_update.rightCols<3>() = d_pixel_d_left;
    }
    if (jacobians[1]) {
      double rotation[9];  // column-major
      ceres::AngleAxisToRotationMatrix(update, rotation);
      const Eigen::Map<const Eigen::Matrix3d> turn(rotation);
      Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>> d_world(jacobians[1]);
      d_world = d_pixel_d_left * turn * camera_from_world_.rotation.toRotationMatrix();
    }
    return true;
  }

 private:
  const StereoRig& rig_;
  RigidTransform camera_from_world_;
  int side_;
  Eigen::Vector2d seen_;
};

// The pixel error of one observation with the present pose and point.
std::optional<double> reprojectionErrorPx(const BundleKeyframe& keyframe, const Eigen::Vector3d& world, int side,
                                          const Eigen::Vector2d& pixel, const StereoRig& problem_rig) {
  const StereoRig& rig = keyframe.rig ? *keyframe.rig : problem_rig;
  const Eigen::Vector3d in_left = keyframe.world_from_camera.inverse() * world;
  const std::optional<ProjectionWithJacobian> projection =
      rig.camera(side).projectWithJacobian(rig.inCamera(side, in_left), Channel::kGreen, ImageBounds::kUnbounded);
  if (!projection) return std::nullopt;
  return (projection->pixel - pixel).norm();
}

}  // namespace

BundleAdjustmentSummary adjustBundle(std::vector<BundleKeyframe>& keyframes, std::vector<BundleLandmark>& landmarks,
                                     const StereoRig& rig, const BundleAdjustmentOptions& options) {
  BundleAdjustmentSummary summary;
  std::vector<RigidTransform> camera_from_world;
  for (const BundleKeyframe& keyframe : keyframes) camera_from_world.push_back(keyframe.world_from_camera.inverse());
  std::vector<std::array<double, 6>> updates(keyframes.size(), std::array<double, 6>{});
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::HuberLoss huber(options.huber_px);
  double squares = 0;
  for (BundleLandmark& landmark : landmarks) {
    int used = 0;
    for (const BundleObservation& o : landmark.observations) {
      const std::optional<double> error =
          reprojectionErrorPx(keyframes[o.keyframe], landmark.world, o.side, o.pixel, rig);
      if (!error) continue;
      const StereoRig& seen_by = keyframes[o.keyframe].rig ? *keyframes[o.keyframe].rig : rig;
      problem.AddResidualBlock(new RefractiveReprojection(seen_by, camera_from_world[o.keyframe], o.side, o.pixel),
                               &huber, updates[o.keyframe].data(), landmark.world.data());
      squares += *error * *error;
      ++used;
    }
    if (used == 0) continue;
    ++summary.landmarks;
    summary.observations += used;
  }
  if (summary.observations == 0) return summary;  // and no observation has an error
  summary.rms_before_px = std::sqrt(squares / summary.observations);
  for (size_t k = 0; k < keyframes.size(); ++k) {
    if (keyframes[k].fixed && problem.HasParameterBlock(updates[k].data())) {
      problem.SetParameterBlockConstant(updates[k].data());
    }
  }
  ceres::Solver::Options solver;
  // Many points, few poses: the Schur complement on the poses, dense for
  // a sliding window (at most 20 keyframes, --window-keyframes' limit),
  // sparse for a whole dive (each keyframe shares landmarks with its
  // neighbours and the loops' revisits only).
  constexpr size_t kDensePosesAtMost = 20;
  solver.linear_solver_type = keyframes.size() <= kDensePosesAtMost ? ceres::DENSE_SCHUR : ceres::SPARSE_SCHUR;
  solver.max_num_iterations = options.max_iterations;
  solver.num_threads = options.threads;
  ceres::Solver::Summary report;
  ceres::Solve(solver, &problem, &report);
  summary.converged = report.termination_type == ceres::CONVERGENCE;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    // Fixed, or seen by none of the problem's landmarks: left as it came.
    if (!problem.HasParameterBlock(updates[k].data()) || problem.IsParameterBlockConstant(updates[k].data())) continue;
    const double* update = updates[k].data();
    keyframes[k].world_from_camera =
        updatedOnTheLeft(camera_from_world[k], Eigen::Vector3d(update[0], update[1], update[2]),
                         Eigen::Vector3d(update[3], update[4], update[5]))
            .inverse();
  }
  squares = 0;
  int counted = 0;
  for (BundleLandmark& landmark : landmarks) {
    for (BundleObservation& o : landmark.observations) {
      o.error_after_px = reprojectionErrorPx(keyframes[o.keyframe], landmark.world, o.side, o.pixel, rig);
      if (!o.error_after_px) continue;
      squares += *o.error_after_px * *o.error_after_px;
      ++counted;
    }
  }
  summary.rms_after_px = counted > 0 ? std::sqrt(squares / counted) : 0;
  return summary;
}

}  // namespace hullmap
