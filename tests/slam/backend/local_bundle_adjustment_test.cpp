// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/local_bundle_adjustment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "rig/default_rig.h"

namespace hullmap {
namespace {

RigidTransform poseAlong(double x_m, double yaw_deg) {
  RigidTransform pose;
  pose.translation = Eigen::Vector3d(x_m, 0.2 * x_m, 0);
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
  return pose;
}

RigidTransform nudged(const RigidTransform& pose, const Eigen::Vector3d& shift_m, double turn_deg) {
  RigidTransform result = pose;
  result.translation += shift_m;
  result.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(turn_deg * M_PI / 180, Eigen::Vector3d::UnitX())) * pose.rotation;
  return result;
}

// Three keyframes 4 cm apart over points on a wavy surface 0.5 to 0.7 m
// away, seen in both images of each keyframe with 0.1 px of noise; the
// second and third keyframes and every point start off, the first is
// fixed.
struct Scene {
  StereoRig rig = defaultRig();
  std::vector<RigidTransform> truth{poseAlong(0, 0), poseAlong(0.04, 1), poseAlong(0.08, 2)};
  std::vector<BundleKeyframe> keyframes;
  std::vector<BundleLandmark> landmarks;
  std::vector<Eigen::Vector3d> true_points;  // one per landmark

  explicit Scene(double outlier_share) {
    std::mt19937_64 random(3);
    std::normal_distribution<double> noise(0, 0.1), offset(0, 0.002);
    std::uniform_real_distribution<double> spread(-0.3, 0.35), unit(0, 1);
    keyframes = {{truth[0], true},
                 {nudged(truth[1], {0.004, -0.003, 0.002}, 0.3), false},
                 {nudged(truth[2], {-0.003, 0.004, -0.004}, -0.4), false}};
    for (int i = 0; i < 300; ++i) {
      const double x = spread(random), y = spread(random);
      const Eigen::Vector3d point(x, y, 0.6 + 0.1 * std::sin(9 * x) * std::cos(7 * y));
      BundleLandmark landmark{point + Eigen::Vector3d(offset(random), offset(random), offset(random)), {}};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d in_left = truth[k].inverse() * point;
        for (int side = 0; side < 2; ++side) {
          const auto pixel = side == 0 ? rig.left.project(in_left, Channel::kGreen)
                                       : rig.right.project(rig.right_from_left * in_left, Channel::kGreen);
          if (!pixel) continue;
          Eigen::Vector2d seen = *pixel + Eigen::Vector2d(noise(random), noise(random));
          if (unit(random) < outlier_share) seen += Eigen::Vector2d(25, -15);  // a wrong sighting
          landmark.observations.push_back({k, side, seen, std::nullopt});
        }
      }
      if (landmark.observations.size() < 4) continue;
      landmarks.push_back(std::move(landmark));
      true_points.push_back(point);
    }
  }
};

void expectNearTruth(const Scene& scene, double metres, double degrees) {
  for (int k = 0; k < 3; ++k) {
    const RigidTransform& pose = scene.keyframes[k].world_from_camera;
    EXPECT_LT((pose.translation - scene.truth[k].translation).norm(), metres) << k;
    EXPECT_LT(pose.rotation.angularDistance(scene.truth[k].rotation) * 180 / M_PI, degrees) << k;
  }
}

TEST(LocalBundleAdjustment, BringsKeyframesAndPointsBackToTheTruth) {
  Scene scene(0);
  ASSERT_GT(scene.landmarks.size(), 200u);
  const BundleAdjustmentSummary summary = adjustBundle(scene.keyframes, scene.landmarks, scene.rig);
  EXPECT_GT(summary.rms_before_px, 5.0);
  EXPECT_LT(summary.rms_after_px, 0.15);  // the noise, 0.1 px a coordinate
  EXPECT_EQ(summary.landmarks, static_cast<int>(scene.landmarks.size()));
  expectNearTruth(scene, 1e-4, 0.01);
  EXPECT_EQ(scene.keyframes[0].world_from_camera.translation, scene.truth[0].translation);  // fixed
  double worst_point = 0;
  for (size_t i = 0; i < scene.landmarks.size(); ++i) {
    worst_point = std::max(worst_point, (scene.landmarks[i].world - scene.true_points[i]).norm());
  }
  EXPECT_LT(worst_point, 1e-3);
}

// One sighting in twenty 29 px off: the Huber loss keeps the poses.
TEST(LocalBundleAdjustment, HoldsAgainstWrongSightings) {
  Scene scene(0.05);
  adjustBundle(scene.keyframes, scene.landmarks, scene.rig);
  expectNearTruth(scene, 3e-4, 0.02);
}

}  // namespace
}  // namespace hullmap
