// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "features/stereo_features.h"
#include "odometry/image_shift.h"

namespace hullmap {

// The motion of the rig between two stereo frames from their landmarks:
// descriptors matched both ways; a RANSAC over three matched landmarks at
// a time (the rigid motion of their triangulated points, Umeyama),
// counting as inliers the matches whose points agree within their
// covariances; then the motion refined on the exact refractive pixel
// reprojection error of the inliers' points in both images of the other
// frame, each way (Gauss-Newton, Huber weights).
struct MotionEstimationOptions {
  double ratio = 0.9;          // best against second-best descriptor
  int max_hamming = 64;
  int ransac_iterations = 400;  // at most; fewer once the inliers make more pointless
  double confidence = 0.999;
  // The squared Mahalanobis distance of a point pair's difference that
  // counts as agreement: chi-square with 3 degrees of freedom at 99.9 %.
  double inlier_chi2 = 16.27;
  int min_inliers = 12;
  double huber_px = 1.0;
  int refinement_iterations = 10;
  // With a guess of how far the image moved: the later landmarks within
  // this of where an earlier one would have moved are its only candidates.
  double guided_radius_px = 48;
};

struct MotionEstimate {
  bool found = false;
  RigidTransform earlier_from_later;  // maps the later frame's left camera frame into the earlier's
  int matches = 0;        // descriptor matches
  int inliers = 0;        // after the refinement, within 3 px in all four images
  double rms_px = 0;      // reprojection error of the inliers
  std::vector<std::pair<int, int>> inlier_pairs;  // (earlier feature, later feature)
};

// `seed` makes the RANSAC's samples repeatable (the frame's index, say).
// `image_shift`, where given, is how the left image moved (odometry/
// image_shift.h): the descriptors are then matched only near where it
// puts each landmark, which finds pairs a whole-image match loses among
// look-alikes.
MotionEstimate estimateMotion(const StereoFeatures& earlier, const StereoFeatures& later, const StereoRig& rig,
                              const MotionEstimationOptions& options, std::uint64_t seed,
                              const std::optional<ImageShift>& image_shift = std::nullopt);

}  // namespace hullmap
