// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/global_bundle_adjustment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "support/lawn_mower_survey.h"
#include "support/plate_stereo.h"

namespace hullmap {
namespace {

using testing_support::PlateStereo;
using testing_support::lawnMowerPoses;
using testing_support::turningTooFarAtEveryStep;

// Every landmark of the first `within` keyframes, seen in each other one
// of them where the exact model projects its point at the true poses, off
// by 0.1 px of noise: the sightings a patch alignment would find. Every
// fourth landmark only, so that the problem stays small.
std::vector<LandmarkTrack> trueTracks(const PlateStereo& scene, const std::vector<RigidTransform>& truth,
                                      const std::vector<StereoFeatures>& features, size_t within) {
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0, 0.1);
  std::vector<LandmarkTrack> tracks;
  for (size_t k = 0; k < within; ++k) {
    for (size_t i = 0; i < features[k].size(); i += 4) {
      const Eigen::Vector3d world = truth[k] * features[k].points[i];
      LandmarkTrack track{static_cast<int>(k), i, {}};
      for (size_t j = 0; j < within; ++j) {
        if (j == k) continue;
        const Eigen::Vector3d in_left = truth[j].inverse() * world;
        for (int side = 0; side < 2; ++side) {
          const std::optional<Eigen::Vector2d> pixel =
              scene.rig.camera(side).project(scene.rig.inCamera(side, in_left), Channel::kGreen);
          if (pixel) track.sightings.push_back({static_cast<int>(j), side, *pixel + Eigen::Vector2d(noise(random), noise(random))});
        }
      }
      if (!track.sightings.empty()) tracks.push_back(std::move(track));
    }
  }
  return tracks;
}

// The plate's lawn-mower survey, its keyframes at their true poses and
// their landmarks.
struct Survey {
  PlateStereo scene;
  std::vector<RigidTransform> truth = lawnMowerPoses(4);  // 8 keyframes
  std::vector<StereoFeatures> features;
  Survey() {
    for (const RigidTransform& pose : truth) features.push_back(scene.featuresAt(pose));
  }
  std::vector<GlobalKeyframe> placedAt(const std::vector<RigidTransform>& poses) const {
    std::vector<GlobalKeyframe> keyframes;
    for (size_t k = 0; k < poses.size(); ++k) keyframes.push_back({poses[k], &features[k], &scene.rig});
    return keyframes;
  }
};

// The survey's 8 keyframes, and 14 more that no landmark ties to any
// (their images not compared): a problem of more poses than a sliding
// window's, solved on the sparse Schur complement.
TEST(GlobalBundleAdjustment, BringsDriftedKeyframesToWhereTheirLandmarksWereSeen) {
  const Survey survey;
  std::vector<RigidTransform> odometry = turningTooFarAtEveryStep(survey.truth);
  ASSERT_GT((odometry.back().translation - survey.truth.back().translation).norm(), 0.001);
  std::vector<LandmarkTrack> tracks = trueTracks(survey.scene, survey.truth, survey.features, survey.truth.size());
  // One landmark named twice, its sightings split between the two with one
  // in both: merged.
  LandmarkTrack second_half = tracks.front();
  const size_t half = second_half.sightings.size() / 2;
  tracks.front().sightings.resize(half + 1);
  second_half.sightings.erase(second_half.sightings.begin(), second_half.sightings.begin() + half);
  tracks.push_back(second_half);
  std::vector<GlobalKeyframe> keyframes = survey.placedAt(odometry);
  for (int extra = 0; extra < 14; ++extra) {
    RigidTransform elsewhere = odometry.back();
    elsewhere.translation.x() += 0.1 * (extra + 1);
    keyframes.push_back({elsewhere, &survey.features.back(), &survey.scene.rig});
  }

  GlobalBundleAdjustmentSummary summary;
  const std::vector<RigidTransform> adjusted = adjustWholeDive(keyframes, tracks, {}, &summary);
  ASSERT_EQ(adjusted.size(), keyframes.size());
  EXPECT_EQ(summary.keyframes, 8);
  EXPECT_EQ(summary.gauges, 1);
  EXPECT_EQ(summary.landmarks, static_cast<int>(tracks.size()) - 1);
  size_t sightings = 0;
  for (const LandmarkTrack& track : tracks) sightings += 2 + track.sightings.size();
  EXPECT_EQ(summary.observations, static_cast<int>(sightings) - 2 - 1);  // the repeated landmark's own two, its shared sighting
  EXPECT_EQ(summary.observations_dropped, 0);
  EXPECT_GT(summary.rms_before_px, 3.0);
  EXPECT_LT(summary.rms_after_px, 0.2);
  EXPECT_TRUE(summary.converged);
  // The first keyframe holds the frame; every other comes back to the truth.
  EXPECT_LT((adjusted[0].translation - survey.truth[0].translation).norm(), 1e-12);
  for (size_t k = 1; k < survey.truth.size(); ++k) {
    EXPECT_LT((adjusted[k].translation - survey.truth[k].translation).norm(), 1e-4) << k;
    EXPECT_LT(adjusted[k].rotation.angularDistance(survey.truth[k].rotation) * 180 / M_PI, 0.01) << k;
  }
  for (size_t k = survey.truth.size(); k < keyframes.size(); ++k) {
    EXPECT_EQ(adjusted[k].translation, keyframes[k].world_from_camera.translation) << k;
  }
}

// Keyframes 0 to 3 tied together, 4 and 5 to each other but not to them
// (a new segment no loop reached), 7 to nothing; a sighting 20 px off; and
// keyframe 6 tied to 5 only by landmarks whose stereo partners are 15 px
// off its epipolar curves. Each tied group keeps its first keyframe where
// it was; the wrong sighting is dropped, and so are keyframe 6's landmarks,
// which leaves it untied: it keeps the pose it came with, not the one the
// first solve pulled it to.
TEST(GlobalBundleAdjustment, HoldsEachGroupByItsFirstKeyframeAndDropsWrongSightings) {
  Survey survey;
  const std::vector<RigidTransform> start = turningTooFarAtEveryStep(survey.truth);
  std::vector<LandmarkTrack> tracks;
  for (const LandmarkTrack& track : trueTracks(survey.scene, survey.truth, survey.features, 6)) {
    LandmarkTrack kept{track.keyframe, track.feature, {}};
    const bool first_group = track.keyframe < 4;
    for (const KeyframeSighting& s : track.sightings) {
      if ((s.keyframe < 4) == first_group) kept.sightings.push_back(s);
    }
    if (!kept.sightings.empty()) tracks.push_back(std::move(kept));
  }
  ASSERT_FALSE(tracks.empty());
  tracks.front().sightings.front().pixel += Eigen::Vector2d(20, 0);
  StereoFeatures& sixth = survey.features[6];
  int bad_observations = 0;
  for (size_t i = 0; i < sixth.size(); i += sixth.size() / 4) {
    const Eigen::Vector3d in_fifth = survey.truth[5].inverse() * (survey.truth[6] * sixth.points[i]);
    LandmarkTrack bridge{6, i, {}};
    for (int side = 0; side < 2; ++side) {
      const std::optional<Eigen::Vector2d> pixel =
          survey.scene.rig.camera(side).project(survey.scene.rig.inCamera(side, in_fifth), Channel::kGreen);
      if (pixel) bridge.sightings.push_back({5, side, *pixel});
    }
    if (bridge.sightings.empty()) continue;
    sixth.right_pixels[i].y() += 15;
    bad_observations += 2 + static_cast<int>(bridge.sightings.size());
    tracks.push_back(std::move(bridge));
  }
  ASSERT_GT(bad_observations, 0);

  GlobalBundleAdjustmentSummary summary;
  const std::vector<RigidTransform> adjusted = adjustWholeDive(survey.placedAt(start), tracks, {}, &summary);
  EXPECT_EQ(summary.keyframes, 6);
  EXPECT_EQ(summary.gauges, 2);
  EXPECT_EQ(summary.observations_dropped, 1 + bad_observations);
  EXPECT_LT(summary.rms_after_px, 0.2);
  for (const size_t fixed : {size_t{0}, size_t{4}, size_t{6}, size_t{7}}) {
    EXPECT_LT((adjusted[fixed].translation - start[fixed].translation).norm(), 1e-12) << fixed;
    EXPECT_LT(adjusted[fixed].rotation.angularDistance(start[fixed].rotation), 1e-12) << fixed;
  }
  // Within each group the motions are the true ones.
  for (const auto& [anchor, k] : {std::pair<size_t, size_t>{0, 3}, std::pair<size_t, size_t>{4, 5}}) {
    const RigidTransform estimated = adjusted[anchor].inverse() * adjusted[k];
    const RigidTransform truth = survey.truth[anchor].inverse() * survey.truth[k];
    EXPECT_LT((estimated.translation - truth.translation).norm(), 1e-4) << k;
  }
}

}  // namespace
}  // namespace hullmap
