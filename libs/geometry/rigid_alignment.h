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

}  // namespace hullmap
