// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/survey.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hullmap {
namespace {

const HullForm kHull{30.0, 6.0, 5.0, 1.5};

// Distance from a world point to the hull's section curve, computed
// directly from the three pieces (independent of intersectHull).
double distanceToHull(const Eigen::Vector3d& p) {
  const double y = p.y(), z = p.z();
  const double side = (z <= 0 && z >= -3.5) ? std::abs(y - 6.0) : INFINITY;
  const double bottom = (y >= 0 && y <= 4.5) ? std::abs(z + 5.0) : INFINITY;
  const double dy = y - 4.5, dz = z + 3.5;
  const double bilge = (dy >= 0 && dz <= 0) ? std::abs(std::hypot(dy, dz) - 1.5) : INFINITY;
  return std::min({side, bottom, bilge});
}

SurveyPlan plan(unsigned seed, double wobble_deg) {
  SurveyPlan survey;
  survey.x_start_m = 10;
  survey.x_end_m = 11;
  survey.s_start_m = 2.5;   // down the side and round the bilge
  survey.s_end_m = 4.5;
  survey.transect_spacing_m = 0.5;
  survey.wobble_deg = wobble_deg;
  survey.seed = seed;
  return survey;
}

TEST(Survey, FliesTransectsAtTheStandOff) {
  const std::vector<StampedPose> poses = lawnMowerSurvey(kHull, plan(1, 0.0));
  // 5 transects (s = 2.5 .. 4.5 every 0.5) of 1 m at 0.06 m a frame: 17 frames each.
  ASSERT_EQ(poses.size(), 5u * 17u);
  for (size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Vector3d centre = poses[i].world_from_camera.translation;
    EXPECT_NEAR(distanceToHull(centre), 0.6, 1e-12) << i;
    if (i > 0) {
      EXPECT_GT(poses[i].timestamp_s, poses[i - 1].timestamp_s);
    }
  }
  // Lawn-mower: the second transect runs back along the ship.
  EXPECT_NEAR(poses[17].world_from_camera.translation.x(), 11.0, 1e-12);
  EXPECT_NEAR(poses[18].world_from_camera.translation.x(), 11.0 - 0.06, 1e-12);
}

TEST(Survey, WobblesWithinItsAmplitudeAndRepeatsForOneSeed) {
  const std::vector<StampedPose> level = lawnMowerSurvey(kHull, plan(7, 0.0));
  const std::vector<StampedPose> wobbly = lawnMowerSurvey(kHull, plan(7, 3.0));
  const std::vector<StampedPose> again = lawnMowerSurvey(kHull, plan(7, 3.0));
  const std::vector<StampedPose> other = lawnMowerSurvey(kHull, plan(8, 3.0));
  double largest = 0, differs = 0;
  for (size_t i = 0; i < level.size(); ++i) {
    largest = std::max(largest, level[i].world_from_camera.rotation.angularDistance(wobbly[i].world_from_camera.rotation));
    EXPECT_EQ(wobbly[i].world_from_camera.rotation.coeffs(), again[i].world_from_camera.rotation.coeffs());
    differs = std::max(differs, wobbly[i].world_from_camera.rotation.angularDistance(other[i].world_from_camera.rotation));
  }
  EXPECT_GT(largest, 0.5 * M_PI / 180);
  EXPECT_LT(largest, std::sqrt(3.0) * 3.0 * M_PI / 180 + 1e-9);
  EXPECT_GT(differs, 0.1 * M_PI / 180);
}

TEST(Survey, DriftsTowardsAndAwayFromTheHullWithinItsAmplitude) {
  const std::vector<StampedPose> held = lawnMowerSurvey(kHull, plan(7, 3.0));
  SurveyPlan drifting = plan(7, 3.0);
  drifting.standoff_wander_m = 0.2;
  const std::vector<StampedPose> poses = lawnMowerSurvey(kHull, drifting);
  ASSERT_EQ(poses.size(), held.size());
  double nearest = INFINITY, farthest = 0;
  for (size_t i = 0; i < poses.size(); ++i) {
    const double distance = distanceToHull(poses[i].world_from_camera.translation);
    nearest = std::min(nearest, distance);
    farthest = std::max(farthest, distance);
    // The drift moves the camera along the normal only: the wobble stays.
    EXPECT_EQ(poses[i].world_from_camera.rotation.coeffs(), held[i].world_from_camera.rotation.coeffs());
  }
  EXPECT_GE(nearest, 0.6 - 0.2 - 1e-9);
  EXPECT_LE(farthest, 0.6 + 0.2 + 1e-9);
  // Three sines over 85 frames (17 s) come near their amplitude somewhere.
  EXPECT_GT(farthest - nearest, 0.15);
  SurveyPlan too_far = drifting;
  too_far.standoff_wander_m = 0.4;
  EXPECT_THROW(lawnMowerSurvey(kHull, too_far), InputError);
}

TEST(Survey, RefusesImpossiblePlans) {
  SurveyPlan beyond = plan(1, 0);
  beyond.x_end_m = 40;
  EXPECT_THROW(lawnMowerSurvey(kHull, beyond), InputError);
  SurveyPlan still = plan(1, 0);
  still.speed_m_s = 0;
  EXPECT_THROW(lawnMowerSurvey(kHull, still), InputError);
  EXPECT_NEAR(transectSpacing(M_PI / 2, 0.5, 0.5), 0.5, 1e-12);
}

}  // namespace
}  // namespace hullmap
