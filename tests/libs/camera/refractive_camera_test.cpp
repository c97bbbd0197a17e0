// SPDX-License-Identifier: GPL-3.0-or-later
#include "camera/refractive_camera.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <random>
#include <tuple>
#include <vector>

#include "camera_fixtures.h"
#include "core/error.h"

namespace hullmap {
namespace {

using testing::LensKind;

constexpr double kDepthsM[] = {0.05, 0.08, 0.12, 0.2, 0.3, 0.5, 0.75, 1.0, 1.5, 3.0, 7.0, 15.0, 30.0, 50.0};

struct Worst {
  double error_px = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  double depth_m = 0;
};

class RefractiveRoundTrip : public ::testing::TestWithParam<std::tuple<LensKind, double, Channel>> {};

// Pixel -> ray in water -> point at each depth -> pixel, over a dense grid
// of the whole valid image (the border rows and columns included).
TEST_P(RefractiveRoundTrip, IsExactOverTheWholeImageAndAllDepths) {
  const auto [kind, tilt_deg, channel] = GetParam();
  const RefractiveCamera camera = testing::makeCamera(kind, tilt_deg);
  Worst worst;
  int checked = 0;
  for (double v = -0.5; v <= 767.5; v += (v < 760 ? 12 : 1)) {
    for (double u = -0.5; u <= 1023.5; u += (u < 1016 ? 12 : 1)) {
      const Eigen::Vector2d pixel(u, v);
      const std::optional<Ray> ray = camera.backproject(pixel, channel);
      ASSERT_TRUE(ray) << "pixel " << u << " " << v;
      for (double depth : kDepthsM) {
        // Depth along the port normal beyond the outer surface keeps every
        // point in water for tilted ports too.
        const double along = depth / camera.port().normal.dot(ray->direction);
        const Eigen::Vector3d point = ray->origin + along * ray->direction;
        const std::optional<Eigen::Vector2d> back = camera.project(point, channel);
        ASSERT_TRUE(back) << "pixel " << u << " " << v << " depth " << depth;
        const double error = (*back - pixel).norm();
        if (error > worst.error_px) worst = {error, pixel, depth};
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 60000);
  EXPECT_LE(worst.error_px, 1e-9) << "at pixel " << worst.pixel.transpose() << ", "
                                  << worst.depth_m << " m beyond the port";
  std::printf("worst round trip %.3g px at pixel (%.1f, %.1f), %.2f m beyond the port\n",
              worst.error_px, worst.pixel.x(), worst.pixel.y(), worst.depth_m);
}

INSTANTIATE_TEST_SUITE_P(
    LensesTiltsChannels, RefractiveRoundTrip,
    ::testing::Combine(::testing::Values(LensKind::kPinhole, LensKind::kOpenCv, LensKind::kFisheye),
                       ::testing::Values(0.0, 4.0, 10.0),
                       ::testing::Values(Channel::kRed, Channel::kBlue)),
    [](const auto& info) {
      return std::string(testing::lensKindName(std::get<0>(info.param))) + "_tilt" +
             std::to_string(static_cast<int>(std::get<1>(info.param))) + "_" +
             channelName(std::get<2>(info.param));
    });

// Random rigs: focal lengths, distortions, port tilts up to 10 degrees in any
// direction, port distances of 1 to 31 mm and thicknesses of 3 to 33 mm,
// port indices 1.45 to 1.75, and now and then an oil-filled housing
// (inner index up to 1.5, above water's, so that steep rays are totally
// reflected). Every pixel that sees water round-trips at depths from 5 cm to 50 m.
TEST(RefractiveCamera, RoundTripHoldsForRandomRigs) {
  std::mt19937_64 random(123);
  std::uniform_real_distribution<double> unit(0, 1);
  double worst = 0;
  long checked = 0;
  for (int rig = 0; rig < 60; ++rig) {
    Distortion distortion;
    Intrinsics intrinsics{350 + 200 * unit(random), 350 + 200 * unit(random), 500 + 20 * unit(random),
                          380 + 20 * unit(random)};
    if (rig % 3 == 1) {
      distortion.model = DistortionModel::kOpenCv;
      distortion.coefficients = {-0.1 * unit(random), 0.02 * unit(random), 1e-3 * (unit(random) - 0.5),
                                 1e-3 * (unit(random) - 0.5), -0.002 * unit(random), 0, 0, 0};
    } else if (rig % 3 == 2) {
      distortion.model = DistortionModel::kFisheye;
      distortion.coefficients = {0.05 * (unit(random) - 0.5), 0.01 * (unit(random) - 0.5),
                                 0.002 * (unit(random) - 0.5), 0};
      intrinsics.fx = intrinsics.fy = 420 + 100 * unit(random);
    }
    const double tilt = 10 * unit(random) * M_PI / 180, azimuth = 2 * M_PI * unit(random);
    FlatPort port;
    port.normal = Eigen::Vector3d(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
    port.distance_m = 0.001 + 0.03 * unit(random);
    port.thickness_m = 0.003 + 0.03 * unit(random);
    port.diameter_m = 0.5;
    const double inner = rig % 7 == 0 ? 1.0 + 0.5 * unit(random) : 1.0;
    const RefractiveCamera camera(Lens(ImageSize{1024, 768}, intrinsics, distortion), port,
                                  Media::uniform(RefractiveIndices{inner, 1.45 + 0.3 * unit(random), 1.33 + 0.01 * unit(random)}));
    for (int sample = 0; sample < 1000; ++sample) {
      const Eigen::Vector2d pixel(-0.5 + 1024 * unit(random), -0.5 + 768 * unit(random));
      const std::optional<Ray> ray = camera.backproject(pixel, Channel::kGreen);
      if (!ray) continue;
      const double depth = std::exp(std::log(0.05) + unit(random) * std::log(1000.0));
      const Eigen::Vector3d point = ray->origin + depth / port.normal.dot(ray->direction) * ray->direction;
      const std::optional<Eigen::Vector2d> back = camera.project(point, Channel::kGreen);
      ASSERT_TRUE(back) << "rig " << rig << " pixel " << pixel.transpose() << " depth " << depth;
      worst = std::max(worst, (*back - pixel).norm());
      ++checked;
    }
  }
  EXPECT_GT(checked, 50000);
  EXPECT_LE(worst, 1e-9);
}

TEST(RefractiveCamera, EqualIndicesGiveExactlyThePinhole) {
  for (LensKind kind : {LensKind::kPinhole, LensKind::kOpenCv, LensKind::kFisheye}) {
    const Lens lens = testing::makeLens(kind);
    FlatPort wide = testing::makePort(7.0);
    wide.diameter_m = 1.0;  // straight rays stay steep: keep the corners inside the aperture
    const RefractiveCamera camera(lens, wide, Media::uniform(RefractiveIndices{1.333, 1.333, 1.333}));
    for (double u = 0; u < 1024; u += 64) {
      for (double v = 0; v < 768; v += 64) {
        const Eigen::Vector2d pixel(u, v);
        const std::optional<Ray> ray = camera.backproject(pixel, Channel::kGreen);
        ASSERT_TRUE(ray);
        // The ray in water is the lens ray itself: through the centre of projection.
        EXPECT_NEAR(ray->origin.cross(ray->direction).norm(), 0, 1e-15);
        const Eigen::Vector3d point = ray->origin + 0.7 * ray->direction;
        const std::optional<Eigen::Vector2d> through_port = camera.project(point, Channel::kGreen);
        const std::optional<Eigen::Vector2d> pinhole = lens.projectDirection(point);
        ASSERT_TRUE(through_port && pinhole);
        EXPECT_NEAR((*through_port - *pinhole).norm(), 0, 1e-10);
      }
    }
  }
}

// With every index equal a ray runs straight through the port and leaves
// it (d + t) tan(angle) from the port's axis: a point whose straight ray
// leaves outside the clear aperture is not seen, one just inside is.
TEST(RefractiveCamera, EqualIndicesKeepTheApertureOfTheStraightRay) {
  FlatPort port = testing::makePort(7.0);
  port.diameter_m = 0.03;
  const RefractiveCamera camera(testing::makeLens(LensKind::kPinhole), port,
                                Media::uniform(RefractiveIndices{1.0, 1.0, 1.0}));
  const double limit = 0.5 * port.diameter_m / (port.distance_m + port.thickness_m);  // tan of the widest angle
  const Eigen::Vector3d across = port.normal.unitOrthogonal();
  for (double slope : {0.0, 0.5 * limit, 0.99 * limit, 1.01 * limit, 2 * limit}) {
    const Eigen::Vector3d point = 0.7 * (port.normal + slope * across);
    EXPECT_EQ(camera.projectToImagePlane(point, Channel::kGreen).has_value(), slope < limit) << slope / limit;
  }
}

TEST(RefractiveCamera, PortParallelToTheImageIsRadiallySymmetric) {
  // Square pixels, no distortion, principal point at the image centre.
  const Lens lens(ImageSize{1000, 1000}, Intrinsics{430, 430, 499.5, 499.5}, Distortion{});
  const RefractiveCamera camera(lens, testing::makePort(0.0), testing::seawaterMedia());
  const Eigen::Vector2d centre(499.5, 499.5);
  for (double radius : {0.05, 0.2, 0.3}) {
    const Eigen::Vector3d reference(radius, 0, 0.6);
    const std::optional<Eigen::Vector2d> reference_pixel = camera.project(reference, Channel::kGreen);
    ASSERT_TRUE(reference_pixel);
    const double pixel_radius = (*reference_pixel - centre).norm();
    EXPECT_NEAR(reference_pixel->y(), centre.y(), 1e-12);
    for (double angle = 0.1; angle < 2 * M_PI; angle += 0.37) {
      const Eigen::Vector3d point(radius * std::cos(angle), radius * std::sin(angle), 0.6);
      const std::optional<Eigen::Vector2d> pixel = camera.project(point, Channel::kGreen);
      ASSERT_TRUE(pixel);
      const Eigen::Vector2d offset = *pixel - centre;
      EXPECT_NEAR(offset.norm(), pixel_radius, 1e-10);
      EXPECT_NEAR(std::atan2(offset.y(), offset.x()), std::remainder(angle, 2 * M_PI), 1e-12);
    }
  }
}

TEST(RefractiveCamera, ShowsLateralChromaticAberration) {
  const RefractiveCamera camera = testing::makeCamera(LensKind::kPinhole, 0.0);
  const Eigen::Vector3d corner_point(0.3, 0.2, 0.6);
  const std::optional<Eigen::Vector2d> red = camera.project(corner_point, Channel::kRed);
  const std::optional<Eigen::Vector2d> blue = camera.project(corner_point, Channel::kBlue);
  ASSERT_TRUE(red && blue);
  // Water's index is higher for blue, so a blue ray leaves the lens at a
  // larger angle for the same point: blue lands farther from the centre.
  // The shift is pixels, not noise.
  const Eigen::Vector2d centre(512.85, 404.85);
  EXPECT_GT((*blue - centre).norm(), (*red - centre).norm() + 0.5);
}

TEST(RefractiveCamera, InvisiblePointsAreInvalidNeverNaN) {
  const RefractiveCamera camera = testing::makeCamera(LensKind::kPinhole, 5.0);
  const Channel green = Channel::kGreen;
  EXPECT_FALSE(camera.project({0, 0, -1}, green));                  // behind the camera
  EXPECT_FALSE(camera.project({0, 0, 0}, green));                   // the centre itself
  EXPECT_FALSE(camera.project({0.001, 0, 0.01}, green));            // inside the port
  EXPECT_FALSE(camera.project({5, 0, 0.5}, green));                 // outside the image
  EXPECT_FALSE(camera.project({NAN, 0, 1}, green));
  EXPECT_FALSE(camera.project({0, INFINITY, 1}, green));
  EXPECT_FALSE(camera.project({1e300, 1e300, 1e300}, green));
  EXPECT_FALSE(camera.projectWithJacobian({0, 0, -1}, green));

  // A port with a small clear aperture hides the image corners.
  FlatPort narrow = testing::makePort(0.0);
  narrow.diameter_m = 0.02;
  const RefractiveCamera peephole(testing::makeLens(LensKind::kPinhole), narrow,
                                  testing::seawaterMedia());
  EXPECT_TRUE(peephole.project({0.01, 0, 0.5}, green));
  EXPECT_FALSE(peephole.project({0.4, 0.3, 0.6}, green));
  EXPECT_FALSE(peephole.backproject({1000, 700}, green));

  // Pixels outside the image have no ray.
  EXPECT_FALSE(camera.backproject({-1, 10}, green));
  EXPECT_FALSE(camera.backproject({10, 768}, green));
  EXPECT_FALSE(camera.backproject({NAN, 10}, green));
}

TEST(RefractiveCamera, TotalInternalReflectionLeavesNoRay) {
  // An oil-filled housing (index above water's) reflects steep rays at the
  // port's outer surface: those pixels see no water, and no point maps there.
  const RefractiveCamera camera(testing::makeLens(LensKind::kFisheye), testing::makePort(0.0),
                                Media::uniform(RefractiveIndices{1.47, 1.49, 1.333}));
  EXPECT_TRUE(camera.backproject({512, 390}, Channel::kGreen));
  EXPECT_FALSE(camera.backproject({1023, 767}, Channel::kGreen));
  // Any point in water still has its (less steep) ray.
  const std::optional<Eigen::Vector2d> pixel = camera.project({0.3, 0.2, 0.5}, Channel::kGreen);
  ASSERT_TRUE(pixel);
  const std::optional<Ray> ray = camera.backproject(*pixel, Channel::kGreen);
  ASSERT_TRUE(ray);
}

TEST(RefractiveCamera, RefractsRaysSideBySideAsItRefractsEachAlone) {
  // A tilted port with a small aperture (rays past its rim) and an oil-filled
  // housing (total internal reflection), so that every way to lose a ray occurs.
  FlatPort port = testing::makePort(4.0);
  port.diameter_m = 0.06;
  const RefractiveCamera camera(testing::makeLens(LensKind::kFisheye), port,
                                Media::uniform(RefractiveIndices{1.47, 1.49, 1.333}));
  // One fixed set of pixels, whatever the lane count (2, 4 or 8 with the
  // target's vector unit), taken a packet of kLanes at a time: the counts
  // below are then the same on every CPU.
  constexpr int kPixels = 4000;
  static_assert(kPixels % kLanes == 0, "whole packets");
  std::mt19937_64 random(8);
  std::uniform_real_distribution<double> u(-50, 1074), v(-50, 818);
  std::vector<std::optional<Eigen::Vector3d>> directions(kPixels);
  for (std::optional<Eigen::Vector3d>& direction : directions) {
    const double pixel_u = u(random), pixel_v = v(random);
    direction = camera.lens().backprojectToDirection({pixel_u, pixel_v});
  }
  int kept = 0, lost = 0;
  for (int first = 0; first < kPixels; first += kLanes) {
    LaneVector3 in_air{};
    for (int lane = 0; lane < kLanes; ++lane) {
      // A lane without a direction holds the zero vector, as the renderer's do.
      const Eigen::Vector3d direction = directions[first + lane].value_or(Eigen::Vector3d::Zero());
      in_air.x[lane] = direction.x();
      in_air.y[lane] = direction.y();
      in_air.z[lane] = direction.z();
    }
    for (Channel channel : kAllChannels) {
      LaneVector3 origin, direction;
      const LaneMask valid = camera.raysThroughPort(in_air, channel, origin, direction);
      for (int lane = 0; lane < kLanes; ++lane) {
        const std::optional<Eigen::Vector3d>& in_air_alone = directions[first + lane];
        const std::optional<Ray> alone = in_air_alone ? camera.rayThroughPort(*in_air_alone, channel) : std::nullopt;
        ASSERT_EQ(valid[lane] != 0, alone.has_value()) << "pixel " << first + lane;
        if (!alone) {
          ++lost;
          continue;
        }
        ++kept;
        EXPECT_NEAR((Eigen::Vector3d(origin.x[lane], origin.y[lane], origin.z[lane]) - alone->origin).norm(), 0, 1e-15);
        EXPECT_NEAR((Eigen::Vector3d(direction.x[lane], direction.y[lane], direction.z[lane]) - alone->direction).norm(),
                    0, 1e-15);
      }
    }
  }
  // Both outcomes common: at least a sixth of the 3 x 4000 rays each.
  EXPECT_GT(kept, kPixels / 2);
  EXPECT_GT(lost, kPixels / 2);
}

TEST(RefractiveCamera, RejectsImpossiblePortsAndMedia) {
  const Lens lens = testing::makeLens(LensKind::kPinhole);
  FlatPort backwards = testing::makePort(0.0);
  backwards.normal = -backwards.normal;
  EXPECT_THROW(RefractiveCamera(lens, backwards, testing::seawaterMedia()), InputError);
  FlatPort thin = testing::makePort(0.0);
  thin.thickness_m = -0.001;
  EXPECT_THROW(RefractiveCamera(lens, thin, testing::seawaterMedia()), InputError);
  FlatPort unnormalised = testing::makePort(0.0);
  unnormalised.normal *= 2;
  EXPECT_THROW(RefractiveCamera(lens, unnormalised, testing::seawaterMedia()), InputError);
  Media below_one = testing::seawaterMedia();
  below_one[Channel::kBlue].water = 0.9;
  EXPECT_THROW(RefractiveCamera(lens, testing::makePort(0.0), below_one), InputError);
}

}  // namespace
}  // namespace hullmap
