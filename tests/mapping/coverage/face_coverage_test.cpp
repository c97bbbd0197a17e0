// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/face_coverage.h"

#include <gtest/gtest.h>

#include "geometry/mesh_ray_caster.h"
#include "rig/default_rig.h"
#include "support/painted_plate.h"

namespace hullmap {
namespace {

// The side of the square as large as the footprint, on the plate z = `z`
// (world), of the pixel of `view` that sees `point`: where the water rays
// of the pixel's edges meet the plate.
double pixelFootprint(const FrameView& view, const Eigen::Vector3d& point, double z) {
  const Eigen::Vector2d pixel = *view.camera->project(view.camera_from_world * point, Channel::kGreen);
  const auto on_plate = [&](double du, double dv) {
    const Ray ray = *view.camera->backproject(pixel + Eigen::Vector2d(du, dv), Channel::kGreen);
    const Eigen::Vector3d origin = view.world_from_camera * ray.origin;
    const Eigen::Vector3d direction = view.world_from_camera.rotation * ray.direction;
    return Eigen::Vector3d(origin + (z - origin.z()) / direction.z() * direction);
  };
  const Eigen::Vector3d across = on_plate(0.5, 0) - on_plate(-0.5, 0), down = on_plate(0, 0.5) - on_plate(0, -0.5);
  return std::sqrt(across.cross(down).norm());
}

struct PlateSeen {
  TriangleMesh mesh;
  std::vector<FrameView> views;
  std::vector<FaceCoverage> coverage;
};

// A plate of 4 mm faces at 0.6 m, seen square on at time 5 s and, 0.3 m
// aside, at time 2 s.
PlateSeen plateSeen(const CoverageThresholds& thresholds) {
  PlateSeen s;
  auto camera = std::make_shared<const RefractiveCamera>(defaultRig().left);
  testing_support::appendPlate(s.mesh, 50, 0.1, 0.6);
  RigidTransform aside;
  aside.translation = Eigen::Vector3d(0.3, 0, 0);
  s.views = {{0, true, camera, RigidTransform{}, RigidTransform{}}, {1, true, camera, aside, aside.inverse()}};
  const MeshRayCaster caster(s.mesh);
  FaceVisibilityOptions any_angle;
  any_angle.max_angle_rad = M_PI / 2;
  s.coverage = faceCoverage(s.mesh, s.views, {5.0, 2.0}, visibleViews(s.mesh, caster, s.views, any_angle), thresholds);
  return s;
}

TEST(FaceCoverage, MeasuresTheGroundSampleDistanceAndAngleThroughThePort) {
  const PlateSeen s = plateSeen({});
  // The face pair at the plate's centre, on the optical axis of view 0.
  const FaceCoverage& centre = s.coverage[2 * (25 * 50 + 25)];
  ASSERT_EQ(centre.views, 2);
  const Eigen::Vector3d middle(0.002, 0.002, 0.6);  // near the face pair's shared edge
  const double square_on = pixelFootprint(s.views[0], middle, 0.6), aside = pixelFootprint(s.views[1], middle, 0.6);
  // In water the 2 mm lens sees about 1 mm a pixel at 0.6 m on its axis.
  EXPECT_GT(square_on, 0.0009);
  EXPECT_LT(square_on, 0.0012);
  // Towards the image's edge the port narrows each pixel's angle in water
  // more than the lens's barrel distortion and the slant widen its
  // footprint: the view aside is the finer one.
  EXPECT_LT(aside, square_on);
  EXPECT_NEAR(centre.best_gsd_m, aside, 0.01 * aside);
  EXPECT_NEAR(centre.distance_m, std::hypot(0.3, 0.6), 0.005);
  EXPECT_LT(centre.best_angle_rad, 0.01);  // square on from view 0
  EXPECT_DOUBLE_EQ(centre.first_seen_s, 2.0);
  // From 0.3 m aside the water ray meets the plate at about atan(0.3 / 0.6).
  const FaceCoverage& corner = s.coverage[2 * (25 * 50 + 49)];  // x = +0.1 m, nearer the view aside
  EXPECT_GT(corner.views, 0);
  EXPECT_LT(corner.best_angle_rad, std::atan(0.3 / 0.6));
}

TEST(FaceCoverage, CountsOnlyTheViewsWithinTheThresholdsAsSeenWell) {
  CoverageThresholds strict;
  strict.gsd_m = 0.0005;  // finer than the rig resolves at 0.6 m
  for (const FaceCoverage& face : plateSeen(strict).coverage) {
    EXPECT_EQ(face.views_well, 0);
    EXPECT_TRUE(std::isnan(face.first_seen_well_s));
  }
  CoverageThresholds square;
  square.gsd_m = 0.002;
  square.max_angle_rad = 10 * M_PI / 180;  // the view aside sees the plate at 15 degrees or more
  const PlateSeen s = plateSeen(square);
  const FaceCoverage& centre = s.coverage[2 * (25 * 50 + 25)];
  EXPECT_EQ(centre.views_well, 1);
  EXPECT_DOUBLE_EQ(centre.first_seen_well_s, 5.0);
}

}  // namespace
}  // namespace hullmap
