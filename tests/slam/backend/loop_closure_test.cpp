// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/loop_closure.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "support/lawn_mower_survey.h"
#include "support/plate_stereo.h"

namespace hullmap {
namespace {

using testing_support::PlateStereo;

// Keyframes at the true poses `truth` (their images and landmarks, into
// `features`), placed where the odometry put them, each in its segment;
// their loops closed with at least `min_keyframe_gap` keyframes between a pair.
ClosedLoops closeLoopsOverThePlate(const PlateStereo& scene, const std::vector<RigidTransform>& truth,
                                   const std::vector<RigidTransform>& odometry, const std::vector<int>& segment,
                                   int min_keyframe_gap, std::vector<StereoFeatures>& features) {
  for (const RigidTransform& pose : truth) features.push_back(scene.featuresAt(pose));
  std::vector<LoopClosureKeyframe> keyframes;
  for (size_t k = 0; k < truth.size(); ++k) keyframes.push_back({{odometry[k], &features[k], &scene.rig}, segment[k]});
  const KeyframeImages images = [&features](int k) {
    return std::array<cv::Mat1f, 2>{features[static_cast<size_t>(k)].left_image,
                                    features[static_cast<size_t>(k)].right_image};
  };
  LoopClosureOptions options;
  options.detection.min_keyframe_gap = min_keyframe_gap;
  return closeLoops(keyframes, images, options);
}

// A small lawn-mower survey of the plate: 6 keyframes out along x, 6 back
// 12 cm to the side; its odometry turned a little too far at every step,
// so the way back has drifted.
TEST(LoopClosure, BringsTheWayBackOverTheWayOut) {
  const PlateStereo scene;
  const std::vector<RigidTransform> truth = testing_support::lawnMowerPoses(6);
  const std::vector<RigidTransform> odometry = testing_support::turningTooFarAtEveryStep(truth);
  std::vector<StereoFeatures> features;
  const ClosedLoops result =
      closeLoopsOverThePlate(scene, truth, odometry, std::vector<int>(truth.size(), 0), 3, features);
  const std::vector<RigidTransform>& closed = result.world_from_camera;
  const LoopClosureSummary& summary = result.summary;
  ASSERT_EQ(closed.size(), truth.size());
  EXPECT_GE(summary.closures, 6);
  const double drift = (odometry.back().translation - truth.back().translation).norm();
  ASSERT_GT(drift, 0.005);
  EXPECT_LT((closed.back().translation - truth.back().translation).norm(), drift / 5);
  EXPECT_NEAR(summary.largest_correction_m, drift, drift / 5);
  // The revisits, for the global bundle adjustment: each an earlier
  // keyframe's landmark, seen in a later keyframe where its true point (its
  // corner's ray on the plate) lies.
  ASSERT_GE(result.revisits.size(), 40u * summary.closures / 2);
  std::vector<double> off_px;
  for (const LandmarkTrack& track : result.revisits) {
    const size_t own = static_cast<size_t>(track.keyframe);
    const std::optional<Ray> ray = scene.rig.left.backproject(features[own].left_pixels[track.feature], Channel::kGreen);
    ASSERT_TRUE(ray);
    const Eigen::Vector3d origin = truth[own] * ray->origin, direction = truth[own].rotation * ray->direction;
    const Eigen::Vector3d world = origin + (scene.plate.z() - origin.z()) / direction.z() * direction;
    for (const KeyframeSighting& s : track.sightings) {
      ASSERT_GT(s.keyframe, track.keyframe);
      const Eigen::Vector3d in_left = truth[static_cast<size_t>(s.keyframe)].inverse() * world;
      const std::optional<ProjectionWithJacobian> there = scene.rig.camera(s.side).projectWithJacobian(
          scene.rig.inCamera(s.side, in_left), Channel::kGreen, ImageBounds::kUnbounded);
      ASSERT_TRUE(there);
      off_px.push_back((there->pixel - s.pixel).norm());
    }
  }
  // A window found again far across the view is off by a fraction of a
  // pixel (the port magnifies each part of the view by its own amount,
  // which a shift does not model): most lie within a quarter of a pixel.
  std::sort(off_px.begin(), off_px.end());
  EXPECT_LT(off_px[off_px.size() / 2], 0.25);
  EXPECT_LT(off_px[off_px.size() * 95 / 100], 1.0);
}

// Tracking lost its way at the turn and started a new segment from a
// prediction 2 cm off: the chain's edge there is weak, and the closures
// bring the whole second segment over the first.
TEST(LoopClosure, MovesANewSegmentIntoPlace) {
  const PlateStereo scene;
  const std::vector<RigidTransform> truth = testing_support::lawnMowerPoses(4);
  std::vector<RigidTransform> odometry;
  std::vector<int> segment;
  for (int i = 0; i < 8; ++i) {
    const RigidTransform& pose = truth[static_cast<size_t>(i)];
    segment.push_back(i < 4 ? 0 : 1);
    RigidTransform predicted = pose;
    if (i >= 4) predicted.translation += Eigen::Vector3d(0.015, -0.012, 0.004);
    odometry.push_back(predicted);
  }
  std::vector<StereoFeatures> features;
  const ClosedLoops result = closeLoopsOverThePlate(scene, truth, odometry, segment, 2, features);
  const std::vector<RigidTransform>& closed = result.world_from_camera;
  EXPECT_GE(result.summary.closures, 3);
  for (size_t k = 4; k < truth.size(); ++k) {
    EXPECT_LT((closed[k].translation - truth[k].translation).norm(), 1e-3) << k;
  }
}

}  // namespace
}  // namespace hullmap
