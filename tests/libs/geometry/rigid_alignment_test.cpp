// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/rigid_alignment.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace hullmap {
namespace {

RigidTransform someMotion() {
  RigidTransform motion;
  motion.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  motion.translation = Eigen::Vector3d(4, -2, 9);
  return motion;
}

TEST(AlignRigidly, RecoversAKnownMotionFromNoisyPoints) {
  std::mt19937 random(3);
  std::normal_distribution<double> noise(0, 1e-3);
  std::uniform_real_distribution<double> spread(-2, 2);
  std::vector<Eigen::Vector3d> from, to;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(spread(random), spread(random), spread(random));
    from.push_back(p);
    to.push_back(someMotion() * p + Eigen::Vector3d(noise(random), noise(random), noise(random)));
  }
  const std::optional<RigidTransform> found = alignRigidly(from, to);
  ASSERT_TRUE(found);
  EXPECT_LT((found->translation - someMotion().translation).norm(), 2e-4);
  EXPECT_LT(found->rotation.angularDistance(someMotion().rotation), 1e-4);
  EXPECT_FALSE(alignRigidly({from.begin(), from.begin() + 2}, {to.begin(), to.begin() + 2}));
  EXPECT_FALSE(alignRigidly(std::vector<Eigen::Vector3d>(5, Eigen::Vector3d::Ones()),
                            std::vector<Eigen::Vector3d>(5, Eigen::Vector3d::Zero())));
}

}  // namespace
}  // namespace hullmap
