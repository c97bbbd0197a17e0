// SPDX-License-Identifier: GPL-3.0-or-later
#include "stereo/perspective_rig.h"

#include "camera/perspective_approximation.h"

namespace hullmap {
namespace {

RefractiveCamera perspectiveCamera(const RefractiveCamera& exact, double fit_distance_m) {
  const PerspectiveApproximation fitted = PerspectiveApproximation::fit(exact, fit_distance_m);
  const Media no_refraction = Media::uniform(RefractiveIndices{1.0, 1.0, 1.0});
  return RefractiveCamera(fitted.lens(Channel::kGreen), exact.port(), no_refraction);
}

}  // namespace

StereoRig perspectiveRig(const StereoRig& exact, double fit_distance_m) {
  return StereoRig{perspectiveCamera(exact.left, fit_distance_m), perspectiveCamera(exact.right, fit_distance_m),
                   exact.right_from_left};
}

}  // namespace hullmap
