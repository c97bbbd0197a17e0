// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/rigid_alignment.h"

#include <Eigen/SVD>

namespace hullmap {

std::optional<RigidTransform> alignRigidly(const std::vector<Eigen::Vector3d>& from,
                                           const std::vector<Eigen::Vector3d>& to) {
  if (from.size() != to.size() || from.size() < 3) return std::nullopt;
  Eigen::Vector3d from_mean = Eigen::Vector3d::Zero(), to_mean = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    from_mean += from[i];
    to_mean += to[i];
  }
  from_mean /= static_cast<double>(from.size());
  to_mean /= static_cast<double>(to.size());
  Eigen::Matrix3d cross = Eigen::Matrix3d::Zero();
  double spread = 0;
  for (size_t i = 0; i < from.size(); ++i) {
    cross += (to[i] - to_mean) * (from[i] - from_mean).transpose();
    spread += (from[i] - from_mean).squaredNorm();
  }
  if (!(spread > 1e-18)) return std::nullopt;
  // Umeyama's rotation: U S V^T of the cross-covariance, with S turning a
  // reflection into the nearest rotation.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d sign = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) sign(2, 2) = -1;
  const Eigen::Matrix3d rotation = svd.matrixU() * sign * svd.matrixV().transpose();
  RigidTransform result;
  result.rotation = Eigen::Quaterniond(rotation).normalized();
  result.translation = to_mean - rotation * from_mean;
  return result;
}

}  // namespace hullmap
