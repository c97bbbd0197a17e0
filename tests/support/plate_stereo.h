// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "camera/pixel_rays.h"
#include "features/stereo_features.h"
#include "rig/default_rig.h"
#include "support/speckled_plate.h"

namespace hullmap::testing_support {

// The default rig over a speckled plate 0.6 m away, with what the SLAM
// stage builds of it once (pseudo-rectification, curves, the stereo
// search) and its cameras' water rays, so that a test renders a stereo
// pair from any pose and finds its landmarks. Built in place: the search
// refers to the curves, the curves to the rectification.
struct PlateStereo {
  StereoRig rig = defaultRig();
  PseudoRectification rectification{rig};
  EpipolarCurves curves{rectification};
  StereoSearch search{curves};
  SpeckledPlate plate{0.6};
  PixelRays left_rays{rig.left, Channel::kGreen}, right_rays{rig.right, Channel::kGreen};

  PlateStereo() = default;
  PlateStereo(const PlateStereo&) = delete;
  PlateStereo& operator=(const PlateStereo&) = delete;

  cv::Mat3b leftImage(const RigidTransform& world_from_left) const { return plate.image(left_rays, world_from_left); }
  cv::Mat3b rightImage(const RigidTransform& world_from_left) const {
    return plate.image(right_rays, world_from_left * rig.right_from_left.inverse());
  }
  // The landmarks of the rig at world_from_left.
  StereoFeatures featuresAt(const RigidTransform& world_from_left) const {
    return detectStereoFeatures(leftImage(world_from_left), rightImage(world_from_left), search);
  }
};

}  // namespace hullmap::testing_support
