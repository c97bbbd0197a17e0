// SPDX-License-Identifier: GPL-3.0-or-later
#include "stereo/covisibility.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "rig/default_rig.h"

namespace hullmap {
namespace {

// The true depth map of a camera looking at the plane z = `distance_m` of
// the left camera's frame: each pixel's exact water ray met with the plane.
cv::Mat1f depthOfPlane(const RefractiveCamera& camera, const RigidTransform& camera_from_left, double distance_m) {
  const ImageSize& size = camera.imageSize();
  const RigidTransform left_from_camera = camera_from_left.inverse();
  cv::Mat1f depth(size.height, size.width, 0.0f);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const std::optional<Ray> ray = camera.backproject(Eigen::Vector2d(u, v), Channel::kGreen);
      if (!ray) continue;
      const Eigen::Vector3d origin = left_from_camera * ray->origin;
      const Eigen::Vector3d direction = left_from_camera.rotation * ray->direction;
      if (!(direction.z() > 0)) continue;
      const Eigen::Vector3d point = origin + (distance_m - origin.z()) / direction.z() * direction;
      depth(v, u) = static_cast<float>((camera_from_left * point).z());
    }
  }
  return depth;
}

struct PlaneScene {
  StereoRig rig = defaultRig();
  cv::Mat1f left, right;
  explicit PlaneScene(double distance_m)
      : left(depthOfPlane(rig.left, RigidTransform{}, distance_m)),
        right(depthOfPlane(rig.right, rig.right_from_left, distance_m)) {}
};

TEST(Covisibility, AFrontalPlaneIsCovisibleWhereItsPointsProjectIntoTheRightImage) {
  const PlaneScene scene(0.6);
  const cv::Mat1b mask = covisibleMask(scene.rig, scene.left, scene.right);
  long agree = 0, covisible = 0, pixels = 0;
  for (int v = 0; v < mask.rows; v += 7) {
    for (int u = 0; u < mask.cols; u += 3) {
      if (!(scene.left(v, u) > 0)) continue;
      ++pixels;
      const Ray ray = *scene.rig.left.backproject(Eigen::Vector2d(u, v), Channel::kGreen);
      const Eigen::Vector3d point = *ray.pointAtZ(scene.left(v, u));
      const bool seen_by_right = scene.rig.right.project(scene.rig.right_from_left * point, Channel::kGreen).has_value();
      agree += seen_by_right == (mask(v, u) != 0);
      covisible += mask(v, u) != 0;
    }
  }
  EXPECT_EQ(agree, pixels);
  // The right camera, 12 cm to the right, misses a band along the left
  // image's left edge (about 190 px wide at 0.6 m, the wide angle squeezing
  // the image's edges), and sees the rest.
  EXPECT_GT(covisible, pixels * 0.7);
  EXPECT_LT(covisible, pixels * 0.85);
  const int middle = mask.rows / 2;
  EXPECT_EQ(mask(middle, 0), 0);
  EXPECT_EQ(mask(middle, mask.cols / 2), 255);
  EXPECT_EQ(mask(middle, mask.cols - 1), 255);
}

TEST(Covisibility, APointHiddenFromTheRightCameraIsNotCovisible) {
  const PlaneScene scene(0.6);
  // Something nearer in front of the right camera's central pixels only:
  // the plane behind it is seen by the left camera alone.
  cv::Mat1f right = scene.right.clone();
  const cv::Rect occluder(400, 300, 200, 150);
  right(occluder).setTo(0.4f);
  const cv::Mat1b mask = covisibleMask(scene.rig, scene.left, right);
  const cv::Mat1b unoccluded = covisibleMask(scene.rig, scene.left, scene.right);
  long hidden = 0;
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      if (!unoccluded(v, u)) continue;
      const Eigen::Vector3d point =
          *scene.rig.left.backproject(Eigen::Vector2d(u, v), Channel::kGreen)->pointAtZ(scene.left(v, u));
      const Eigen::Vector2d pixel = *scene.rig.right.project(scene.rig.right_from_left * point, Channel::kGreen);
      // Well inside or well outside the occluder: its border pixels may go either way.
      const bool inside = pixel.x() > occluder.x + 1 && pixel.x() < occluder.x + occluder.width - 2 &&
                          pixel.y() > occluder.y + 1 && pixel.y() < occluder.y + occluder.height - 2;
      const bool outside = pixel.x() < occluder.x - 2 || pixel.x() > occluder.x + occluder.width + 1 ||
                           pixel.y() < occluder.y - 2 || pixel.y() > occluder.y + occluder.height + 1;
      if (inside) {
        EXPECT_EQ(mask(v, u), 0) << u << " " << v;
        ++hidden;
      } else if (outside) {
        EXPECT_EQ(mask(v, u), 255) << u << " " << v;
      }
    }
  }
  EXPECT_GT(hidden, 150 * 100);
}

TEST(Covisibility, RefusesDepthMapsOfAnotherSize) {
  const StereoRig rig = defaultRig();
  const cv::Mat1f small(10, 10, 0.6f);
  const cv::Mat1f whole(rig.left.imageSize().height, rig.left.imageSize().width, 0.6f);
  EXPECT_THROW(covisibleMask(rig, small, whole), InputError);
  EXPECT_THROW(covisibleMask(rig, whole, small), InputError);
}

}  // namespace
}  // namespace hullmap
