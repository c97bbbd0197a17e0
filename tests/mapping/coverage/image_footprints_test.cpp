// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/image_footprints.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "rig/default_rig.h"

namespace hullmap {

namespace {

// A camera 0.6 m off the hull's side at (x, s) = (10, 2), looking square
// at it (camera z into the hull, y down the section), or away from it.
FrameView viewOfTheSide(const HullForm& hull, bool facing) {
  auto camera = std::make_shared<const RefractiveCamera>(defaultRig().left);
  RigidTransform world_from_camera;
  const Eigen::Vector3d forward = facing ? -hull.normalAt(2) : hull.normalAt(2);
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d axes;
  axes << down.cross(forward), down, forward;
  world_from_camera.rotation = Eigen::Quaterniond(axes);
  world_from_camera.translation = hull.pointAt(10, 2) + 0.6 * hull.normalAt(2);
  return {0, true, camera, world_from_camera, world_from_camera.inverse()};
}

TEST(ImageFootprints, LaysTheImageOnTheHullThroughThePortAndNotWhereItLooksAway) {
  const HullForm hull;
  const auto footprints = imageFootprints(hull, {viewOfTheSide(hull, true), viewOfTheSide(hull, false)});
  ASSERT_EQ(footprints.size(), 2u);
  EXPECT_TRUE(footprints[1].empty());
  std::vector<cv::Point2f> polygon;
  for (const Eigen::Vector2d& xs : footprints[0]) polygon.emplace_back(static_cast<float>(xs.x()), static_cast<float>(xs.y()));
  ASSERT_GE(polygon.size(), 100u);
  EXPECT_GT(cv::pointPolygonTest(polygon, cv::Point2f(10, 2), false), 0);
  // About 70 degrees across in water and 55 down: at 0.6 m, some 0.84 m
  // by 0.62 m (less at the corners, which the barrel distortion pulls in).
  const double area = cv::contourArea(polygon);
  EXPECT_GT(area, 0.35);
  EXPECT_LT(area, 0.6);
  Eigen::Vector2d low(INFINITY, INFINITY), high(-INFINITY, -INFINITY);
  for (const Eigen::Vector2d& xs : footprints[0]) {
    low = low.cwiseMin(xs);
    high = high.cwiseMax(xs);
  }
  EXPECT_NEAR(high.x() - low.x(), 0.84, 0.12);
  EXPECT_LT(high.y() - low.y(), high.x() - low.x());
}

}  // namespace
}  // namespace hullmap
