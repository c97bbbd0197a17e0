// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/rigid_alignment.h"

#include <Eigen/SVD>

namespace hullmap {
namespace {

// Umeyama (1991): the rotation from the SVD of the cross-covariance U D V^T,
// with S turning a reflection into the nearest rotation, and the scale
// trace(D S) / (the spread of `from`).
std::optional<SimilarityAlignment> umeyama(const std::vector<Eigen::Vector3d>& from,
                                           const std::vector<Eigen::Vector3d>& to, bool with_scale) {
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
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(cross, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Vector3d sign = Eigen::Vector3d::Ones();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) sign.z() = -1;
  const Eigen::Matrix3d rotation = svd.matrixU() * sign.asDiagonal() * svd.matrixV().transpose();
  SimilarityAlignment result;
  result.scale = with_scale ? svd.singularValues().dot(sign) / spread : 1.0;
  if (!(result.scale > 0)) return std::nullopt;
  result.motion.rotation = Eigen::Quaterniond(rotation).normalized();
  result.motion.translation = to_mean - result.scale * (rotation * from_mean);
  return result;
}

}  // namespace

std::optional<RigidTransform> alignRigidly(const std::vector<Eigen::Vector3d>& from,
                                           const std::vector<Eigen::Vector3d>& to) {
  const std::optional<SimilarityAlignment> alignment = umeyama(from, to, false);
  if (!alignment) return std::nullopt;
  return alignment->motion;
}

std::optional<SimilarityAlignment> alignSimilarly(const std::vector<Eigen::Vector3d>& from,
                                                  const std::vector<Eigen::Vector3d>& to) {
  return umeyama(from, to, true);
}

}  // namespace hullmap
