// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/loop_detection.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "support/plate_stereo.h"

namespace hullmap {
namespace {

using testing_support::PlateStereo;

RigidTransform pose(const Eigen::Vector3d& translation, double yaw_deg) {
  RigidTransform transform;
  transform.translation = translation;
  transform.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
  return transform;
}

// Two keyframes of the plate, the second where `truth` puts it, its pose
// as drifted odometry left it at `estimated`.
struct TwoKeyframes {
  std::vector<StereoFeatures> features;
  std::vector<LoopKeyframe> keyframes;
  TwoKeyframes(const PlateStereo& scene, const RigidTransform& truth, const RigidTransform& estimated) {
    features.push_back(scene.featuresAt(RigidTransform{}));
    features.push_back(scene.featuresAt(truth));
    keyframes = {{RigidTransform{}, &features[0], &scene.rig}, {estimated, &features[1], &scene.rig}};
  }
  // The features keep the luminance they were found on.
  KeyframeImages images() const {
    return [this](int k) {
      const StereoFeatures& f = features[static_cast<size_t>(k)];
      return std::array<cv::Mat1f, 2>{f.left_image, f.right_image};
    };
  }
};

LoopDetectionOptions neighboursCount() {
  LoopDetectionOptions options;
  options.min_keyframe_gap = 1;
  return options;
}

// The next transect, 12 cm to the side, after the odometry drifted 8 mm
// and a quarter of a degree: the closure measures the true motion.
TEST(LoopDetection, FindsThePlateSeenAgainAndMeasuresTheMotion) {
  const PlateStereo scene;
  const RigidTransform truth = pose({0.02, 0.12, 0.01}, 1.0);
  const RigidTransform drifted = pose({0.026, 0.125, 0.007}, 1.25);
  const TwoKeyframes two(scene, truth, drifted);
  LoopDetectionSummary tally;
  const std::vector<LoopClosure> closures = loopsOf(two.keyframes, 1, two.images(), neighboursCount(), tally);
  EXPECT_EQ(tally.candidates, 1);
  ASSERT_EQ(closures.size(), 1u);
  EXPECT_EQ(closures[0].earlier, 0);
  EXPECT_EQ(closures[0].later, 1);
  EXPECT_GT(closures[0].landmarks, 100);
  EXPECT_LT(closures[0].rms_px, 0.3);
  // Over a flat plate a turn about an axis across the view and a shift
  // along the plate look much alike; together they are a few tenths of a
  // millimetre at the plate.
  EXPECT_LT((closures[0].earlier_from_later.translation - truth.translation).norm(), 3e-4);
  EXPECT_LT(closures[0].earlier_from_later.rotation.angularDistance(truth.rotation) * 180 / M_PI, 0.04);
}

// The poses say the second keyframe is over the first one's plate, but it
// sees another part of it, half a metre away: no closure.
TEST(LoopDetection, RejectsAViewOfAnotherPartOfThePlate) {
  const PlateStereo scene;
  const TwoKeyframes two(scene, pose({0.5, 0.3, 0}, 0), pose({0.05, 0.03, 0}, 0));
  LoopDetectionSummary tally;
  EXPECT_TRUE(loopsOf(two.keyframes, 1, two.images(), neighboursCount(), tally).empty());
  EXPECT_EQ(tally.verified, 1);
}

// Keyframes fewer than the gap apart are the sliding window's business.
TEST(LoopDetection, LeavesNeighboursAlone) {
  const PlateStereo scene;
  const RigidTransform truth = pose({0.02, 0.12, 0.01}, 1.0);
  const TwoKeyframes two(scene, truth, truth);
  LoopDetectionSummary tally;
  EXPECT_TRUE(loopsOf(two.keyframes, 1, two.images(), LoopDetectionOptions{}, tally).empty());
  EXPECT_EQ(tally.candidates, 0);
}

}  // namespace
}  // namespace hullmap
