// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "stereo/stereo_rig.h"

namespace hullmap {

// The rigid motion that best maps `from` onto `to` in the least-squares
// sense (Umeyama 1991, scale fixed at 1): to ~ R from + t. Nothing for
// fewer than three pairs or points that all coincide. Three points are
// enough for a minimal sample of a RANSAC, many for a trajectory's
// alignment.
std::optional<RigidTransform> alignRigidly(const std::vector<Eigen::Vector3d>& from,
                                           const std::vector<Eigen::Vector3d>& to);

// The same with a scale as well (Umeyama's similarity): to ~ s R from + t,
// for a monocular trajectory, whose unit is unknown.
struct SimilarityAlignment {
  double scale = 1;
  RigidTransform motion;  // applied after the scale
};
std::optional<SimilarityAlignment> alignSimilarly(const std::vector<Eigen::Vector3d>& from,
                                                  const std::vector<Eigen::Vector3d>& to);

}  // namespace hullmap
