// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/keyframe_window.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "support/plate_stereo.h"

namespace hullmap {
namespace {

using testing_support::PlateStereo;

RigidTransform poseOf(int keyframe) {
  RigidTransform pose;
  pose.translation = Eigen::Vector3d(0.05 * keyframe, 0.01 * keyframe, 0.005 * keyframe);
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.01 * keyframe, Eigen::Vector3d::UnitZ()));
  return pose;
}

// Keyframes of a plate added with poses a millimetre and a few hundredths
// of a degree off, as frame-to-frame tracking leaves them: the window finds
// the landmarks of each in the others' images and brings the poses back.
TEST(KeyframeWindow, AdjustsKeyframesThatShareLandmarks) {
  const PlateStereo scene;
  KeyframeWindowOptions options;
  options.keyframes = 3;
  KeyframeWindow window(options);
  const Eigen::Vector3d offsets[] = {{0, 0, 0}, {0.0008, -0.0006, 0.0005}, {-0.0007, 0.0009, -0.0006},
                                     {0.0009, 0.0005, 0.0007}};
  BundleAdjustmentSummary last;
  for (int k = 0; k < 4; ++k) {
    RigidTransform start = poseOf(k);
    // Each keyframe starts off by its own offset from where the window's
    // adjusted previous one would place it.
    if (k > 0) {
      const RigidTransform previous = window.poses().back().second;
      start = previous * (poseOf(k - 1).inverse() * poseOf(k));
      start.translation += offsets[k];
    }
    last = window.add(k, start, scene.featuresAt(poseOf(k)), scene.rig);
  }
  ASSERT_EQ(window.poses().size(), 3u);  // the oldest left the window
  EXPECT_EQ(window.poses().front().first, 1);
  EXPECT_GT(last.landmarks, 100);
  EXPECT_LT(last.rms_after_px, 0.3);
  // Keyframe 1, fixed since keyframe 0 left, carries its own error; the two
  // after it are adjusted to it: their motion from it is the true one.
  const RigidTransform anchor = window.poses()[0].second;
  for (size_t k = 1; k < 3; ++k) {
    const RigidTransform estimated = anchor.inverse() * window.poses()[k].second;
    const RigidTransform truth = poseOf(1).inverse() * poseOf(static_cast<int>(k) + 1);
    EXPECT_LT((estimated.translation - truth.translation).norm(), 2e-4) << k;
    EXPECT_LT(estimated.rotation.angularDistance(truth.rotation) * 180 / M_PI, 0.02) << k;
  }
  // Keyframe 0 left the window with its sightings, and the later
  // keyframes' sightings in it stay: the whole dive's bundle adjustment
  // needs them.
  int tracks_of_0 = 0, sightings_in_0 = 0;
  for (const LandmarkTrack& track : window.tracks()) {
    EXPECT_FALSE(track.sightings.empty());
    tracks_of_0 += track.keyframe == 0 ? 1 : 0;
    for (const KeyframeSighting& s : track.sightings) {
      EXPECT_NE(s.keyframe, track.keyframe);
      sightings_in_0 += s.keyframe == 0 ? 1 : 0;
    }
  }
  EXPECT_GT(tracks_of_0, 50);
  EXPECT_GT(sightings_in_0, 50);
}

}  // namespace
}  // namespace hullmap
