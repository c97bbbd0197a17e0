// SPDX-License-Identifier: GPL-3.0-or-later
// Restoration on a painted plate in front of the default rig's left camera,
// whose images are formed exactly: each channel of each pixel shows the
// paint where that channel's own water ray meets the plate.
#include "restoration/image_restoration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "camera/pixel_rays.h"
#include "rig/default_rig.h"
#include "restoration/surface_in_view.h"
#include "support/painted_plate.h"

namespace hullmap {
namespace {

using testing_support::appendPlate;
using testing_support::paintedPlateImage;
using testing_support::platePaint;

constexpr double kPlateZ = 0.6;       // m, the plate's distance (camera frame = world frame)
TriangleMesh plate() {
  TriangleMesh mesh;
  appendPlate(mesh, 1, 2.0, kPlateZ);
  return mesh;
}

// Where a channel's ray of pixel (u, v) meets the plate.
std::optional<Eigen::Vector3d> onPlate(const CameraModel& camera, const Eigen::Vector2d& pixel, Channel channel) {
  const std::optional<Ray> ray = camera.backproject(pixel, channel);
  if (!ray) return std::nullopt;
  return ray->pointAtZ(kPlateZ);
}

// The mean absolute difference, per channel, between the image and the
// paint at `truth(u, v)` (skipped where nothing), over every 3rd pixel of
// the image's outer quarter (where the aberration is largest) or of all.
template <typename Image, typename Truth>
std::array<double, 3> meanError(const Image& image, const Truth& truth, bool outer_only) {
  std::array<double, 3> sum{};
  long count = 0;
  for (int v = 2; v < image.rows - 2; v += 3) {
    for (int u = 2; u < image.cols - 2; u += 3) {
      const double dx = (u - 0.5 * image.cols) / image.cols, dy = (v - 0.5 * image.rows) / image.rows;
      if (outer_only && std::max(std::abs(dx), std::abs(dy)) < 0.375) continue;
      const std::optional<Eigen::Vector3d> point = truth(u, v);
      if (!point) continue;
      for (int c = 0; c < 3; ++c) sum[c] += std::abs(image(v, u)[c] - platePaint(point->x(), point->y(), c));
      ++count;
    }
  }
  for (double& s : sum) s /= std::max(count, 1l);
  return sum;
}

TEST(ImageRestoration, PutsRedAndBlueWhereGreenSeesThePlate) {
  const StereoRig rig = defaultRig();
  const RefractiveCamera& camera = rig.left;
  const cv::Mat3b raw = paintedPlateImage(camera, kPlateZ);
  const MeshRayCaster mesh(plate());
  const PixelRays rays(camera, Channel::kGreen);
  const cv::Mat3f surface = surfaceInView(rays, RigidTransform{}, mesh);
  long corrected = 0;
  const cv::Mat3b restored = withoutChromaticAberration(raw, camera, surface, &corrected);
  EXPECT_GT(corrected, static_cast<long>(0.95 * raw.total()));

  // The truth of every channel of a pixel: the paint where its green ray meets the plate.
  const auto green_point = [&](int u, int v) { return onPlate(camera, Eigen::Vector2d(u, v), Channel::kGreen); };
  const std::array<double, 3> before = meanError(raw, green_point, true), after = meanError(restored, green_point, true);
  std::printf("outer quarter, mean error in grey levels: blue %.2f -> %.2f, green %.2f -> %.2f, red %.2f -> %.2f\n",
              before[0], after[0], before[1], after[1], before[2], after[2]);
  EXPECT_NEAR(after[1], before[1], 1e-9);  // green is the reference: untouched
  for (int c : {0, 2}) {
    EXPECT_GT(before[c], 5.0) << "channel " << c << ": the port's aberration shows in the raw image";
    EXPECT_LT(after[c], 2.0) << "channel " << c;  // what bilinear sampling and rounding of the pattern leave
  }
}

TEST(ImageRestoration, TakesTheVirtualPinholesImageThroughEachChannelsOwnProjection) {
  const StereoRig rig = defaultRig();
  const RefractiveCamera& camera = rig.left;
  const cv::Mat3b raw = paintedPlateImage(camera, kPlateZ);
  const MeshRayCaster mesh(plate());
  const VirtualPinhole pinhole = virtualPinholeOf(camera);
  // The paraxial viewpoint lies a few millimetres behind the lens, on its axis.
  EXPECT_LT(pinhole.centre.z(), 0);
  EXPECT_GT(pinhole.centre.z(), -0.02);
  EXPECT_NEAR(pinhole.centre.head<2>().norm(), 0, 1e-3);
  const cv::Mat4b image = distortionFreeImage(raw, camera, pinhole, RigidTransform{}, mesh);

  // A pinhole: pixel (u, v) sees the plate where the straight line from
  // its centre through K^-1 (u, v, 1) meets it.
  const auto pinhole_point = [&](int u, int v) -> std::optional<Eigen::Vector3d> {
    if (image(v, u)[3] == 0) return std::nullopt;
    const Eigen::Vector3d direction((u - pinhole.principal_point.x()) / pinhole.focal_px,
                                    (v - pinhole.principal_point.y()) / pinhole.focal_px, 1);
    return pinhole.centre + (kPlateZ - pinhole.centre.z()) * direction;
  };
  const std::array<double, 3> all = meanError(image, pinhole_point, false);
  std::printf("virtual pinhole, mean error in grey levels: blue %.2f, green %.2f, red %.2f\n", all[0], all[1], all[2]);
  for (int c = 0; c < 3; ++c) EXPECT_LT(all[c], 2.0) << "channel " << c;
  // The midpoints of the raw image's edges reach its edges: it shows the
  // plate but for its corners, which lie beyond the raw image's.
  EXPECT_GT(cv::countNonZero(image.reshape(1, static_cast<int>(image.total())).col(3)),
            static_cast<int>(0.75 * image.total()));
}

}  // namespace
}  // namespace hullmap
