// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/marine_snow.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "rig/default_rig.h"
#include "simulator/renderer.h"

namespace hullmap {
namespace {

const MarineSnow kSnow{1000, 9};

TEST(MarineSnow, HasTheDensityAndSizesItIsGivenTheSameForEveryBoxAndSeed) {
  const std::vector<SnowParticle> big = snowParticlesIn(kSnow, Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
  // 8 m^3 at 1000 per m^3: a Poisson count of standard deviation about 90.
  EXPECT_NEAR(static_cast<double>(big.size()), 8000, 450);
  for (const SnowParticle& particle : big) {
    ASSERT_GE(particle.radius_m, 0.00025);
    ASSERT_LE(particle.radius_m, 0.0025);
  }
  // The particles of a smaller box are those of the larger one inside it, in the same order.
  const Eigen::Vector3d low(-0.33, 0.1, -0.52), high(0.41, 0.77, 0.2);
  std::vector<SnowParticle> inside;
  for (const SnowParticle& particle : big) {
    if ((particle.centre.array() >= low.array()).all() && (particle.centre.array() <= high.array()).all()) {
      inside.push_back(particle);
    }
  }
  const std::vector<SnowParticle> small = snowParticlesIn(kSnow, low, high);
  ASSERT_EQ(small.size(), inside.size());
  for (size_t n = 0; n < small.size(); ++n) {
    ASSERT_EQ(small[n].centre, inside[n].centre);
    ASSERT_EQ(small[n].radius_m, inside[n].radius_m);
  }
  const std::vector<SnowParticle> other = snowParticlesIn(MarineSnow{1000, 10}, low, high);
  ASSERT_FALSE(other.empty());
  EXPECT_NE(other[0].centre, small[0].centre);
  EXPECT_TRUE(snowParticlesIn(MarineSnow{}, low, high).empty());
}

TEST(MarineSnow, ItsBinsMissNoParticleThatARayMeets) {
  const RefractiveCamera camera = defaultRig().left;
  const SnowInView view(kSnow, camera, RigidTransform{}, RigidTransform{});
  // The particles the view may show: those between 5 cm beyond the port and
  // 1.5 m, by brute force (the world frame is the camera's here).
  const FlatPort& port = camera.port();
  std::vector<SnowParticle> eligible;
  for (const SnowParticle& particle : snowParticlesIn(kSnow, Eigen::Vector3d(-2, -2, 0), Eigen::Vector3d(2, 2, 2))) {
    if (port.normal.dot(particle.centre) >= port.distance_m + port.thickness_m + 0.05 && particle.centre.norm() <= 1.5) {
      eligible.push_back(particle);
    }
  }
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  int hits = 0, rays = 0;
  for (const SnowParticle& particle : eligible) {
    const std::optional<Eigen::Vector2d> centre = camera.project(particle.centre, Channel::kGreen);
    if (!centre) continue;
    // Rays of samples round where the particle appears, a little beyond its rim.
    const double reach = 1.2 * 432 * 1.34 * particle.radius_m / particle.centre.z() + 0.6;
    for (int trial = 0; trial < 12; ++trial) {
      const Eigen::Vector2d sample = *centre + reach * Eigen::Vector2d(unit(random), unit(random));
      const long u = std::lround(sample.x()), v = std::lround(sample.y());
      if (u < 0 || v < 0 || u >= camera.imageSize().width || v >= camera.imageSize().height) continue;
      const Channel channel = kAllChannels[trial % 3];
      const std::optional<Ray> ray = camera.backproject(sample, channel);
      if (!ray) continue;
      double nearest = INFINITY;
      for (const SnowParticle& other : eligible) {
        const Eigen::Vector3d to_origin = ray->origin - other.centre;
        const double b = to_origin.dot(ray->direction);
        const double discriminant = b * b - (to_origin.squaredNorm() - other.radius_m * other.radius_m);
        if (discriminant >= 0 && -b - std::sqrt(discriminant) > 0) nearest = std::min(nearest, -b - std::sqrt(discriminant));
      }
      const std::optional<SurfaceSample> hit =
          view.firstHit(static_cast<int>(u), static_cast<int>(v), ray->origin, ray->direction, INFINITY);
      ++rays;
      ASSERT_EQ(hit.has_value(), std::isfinite(nearest)) << "pixel " << u << " " << v;
      if (hit) {
        ++hits;
        ASSERT_NEAR(hit->distance, nearest, 1e-12);
        ASSERT_NEAR(hit->normal.norm(), 1, 1e-9);
        ASSERT_LT(hit->normal.dot(ray->direction), 0);
      }
    }
  }
  EXPECT_GT(view.particleCount(), 300u);
  EXPECT_GT(hits, rays / 20);  // most particles span less than a pixel: many rays pass beside them
}

// A grey wall 0.6 m in front of the camera, as the hull is at the stand-off.
class WallScene : public Scene {
 public:
  std::optional<SurfaceSample> intersect(const Eigen::Vector3d& origin,
                                         const Eigen::Vector3d& direction) const override {
    if (direction.z() <= 0) return std::nullopt;
    SurfaceSample sample;
    sample.distance = (0.6 - origin.z()) / direction.z();
    sample.point = origin + sample.distance * direction;
    sample.normal = -Eigen::Vector3d::UnitZ();
    sample.albedo = Eigen::Vector3f::Constant(0.3f);
    return sample;
  }
};

TEST(MarineSnow, AppearsAsFewBrightSpecksTheSameForTheSameSeed) {
  const StereoRig rig = defaultRig();
  RenderSettings settings;
  settings.samples_per_axis = 1;
  settings.noise_sigma = 0;
  WaterOptics water{{{0.4, 0.1, 0.2}}, {{0.4, 0.1, 0.2}}, {{0.02, 0.1, 0.1}}, MarineSnow{}};
  const cv::Mat3f clear = renderImage(WallScene{}, water, rig.left, Exposure::still({}), settings, 1);
  water.marine_snow = kSnow;
  const cv::Mat3f snowy = renderImage(WallScene{}, water, rig.left, Exposure::still({}), settings, 1);
  const cv::Mat3f again = renderImage(WallScene{}, water, rig.left, Exposure::still({}), settings, 1);
  EXPECT_EQ(cv::norm(snowy, again, cv::NORM_INF), 0);
  int brighter = 0, changed = 0;
  for (int v = 0; v < clear.rows; ++v) {
    for (int u = 0; u < clear.cols; ++u) {
      const float difference = snowy(v, u)[1] - clear(v, u)[1];
      changed += difference != 0;
      brighter += difference > 0.05f;
    }
  }
  EXPECT_GT(brighter, 50);
  EXPECT_LT(changed, static_cast<int>(clear.total() / 100));
}

TEST(MarineSnow, LiesInDifferentPlacesInTheLeftAndTheRightImage) {
  // The particles are near the rig, so their disparity is far larger than
  // the wall's: the specks of the two views hardly ever coincide.
  const StereoRig rig = defaultRig();
  RenderSettings settings;
  settings.samples_per_axis = 1;
  settings.noise_sigma = 0;
  WaterOptics water{{{0.4, 0.1, 0.2}}, {{0.4, 0.1, 0.2}}, {{0.02, 0.1, 0.1}}, MarineSnow{}};
  const Exposure left = Exposure::still({}), right = Exposure::still(rig.right_from_left.inverse());
  const cv::Mat3f clear_left = renderImage(WallScene{}, water, rig.left, left, settings, 1);
  const cv::Mat3f clear_right = renderImage(WallScene{}, water, rig.right, right, settings, 2);
  water.marine_snow = kSnow;
  const cv::Mat3f snowy_left = renderImage(WallScene{}, water, rig.left, left, settings, 1);
  const cv::Mat3f snowy_right = renderImage(WallScene{}, water, rig.right, right, settings, 2);
  int in_left = 0, in_right = 0, in_both = 0;
  for (int v = 0; v < clear_left.rows; ++v) {
    for (int u = 0; u < clear_left.cols; ++u) {
      const bool speck_left = snowy_left(v, u)[1] != clear_left(v, u)[1];
      const bool speck_right = snowy_right(v, u)[1] != clear_right(v, u)[1];
      in_left += speck_left;
      in_right += speck_right;
      in_both += speck_left && speck_right;
    }
  }
  EXPECT_GT(in_left, 50);
  EXPECT_GT(in_right, 50);
  EXPECT_LT(in_both, std::min(in_left, in_right) / 5);
}

}  // namespace
}  // namespace hullmap
