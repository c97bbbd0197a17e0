// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/renderer.h"

#include <gtest/gtest.h>
#include <omp.h>

#include "rig/default_rig.h"

namespace hullmap {
namespace {

// A wall at z = 0.5 m in front of the camera, black for x < 0 and white beyond.
class EdgeScene : public Scene {
 public:
  std::optional<SurfaceSample> intersect(const Eigen::Vector3d& origin,
                                         const Eigen::Vector3d& direction) const override {
    if (direction.z() <= 0) return std::nullopt;
    SurfaceSample sample;
    sample.distance = (0.5 - origin.z()) / direction.z();
    sample.point = origin + sample.distance * direction;
    sample.normal = -Eigen::Vector3d::UnitZ();
    sample.albedo = Eigen::Vector3f::Constant(sample.point.x() < 0 ? 0.0f : 0.8f);
    return sample;
  }
};

// How many pixels of the middle row near the centre lie between 10 % and
// 90 % of the way from the black side to the white side.
int edgeWidth(const cv::Mat3f& image) {
  const int v = image.rows / 2, from = image.cols / 2 - 60, to = image.cols / 2 + 60;
  const float dark = image(v, from)[1], bright = image(v, to)[1];
  int width = 0;
  for (int u = from; u < to; ++u) {
    const float fraction = (image(v, u)[1] - dark) / (bright - dark);
    width += fraction > 0.1f && fraction < 0.9f;
  }
  return width;
}

TEST(Renderer, MotionBlurSmearsAnEdgeOverTheCamerasTravel) {
  const StereoRig rig = defaultRig();
  const EdgeScene scene;
  RenderSettings settings;
  settings.samples_per_axis = 4;
  settings.noise_sigma = 0;
  settings.light_power = 0.5;
  const WaterOptics clear{};
  const RigidTransform still;
  const cv::Mat3f sharp = renderImage(scene, clear, rig.left, Exposure::still(still), settings, 1);
  RigidTransform moved;
  moved.translation = Eigen::Vector3d(0.01, 0, 0);  // 1 cm across the edge while the shutter is open
  const cv::Mat3f blurred = renderImage(scene, clear, rig.left, Exposure{still, moved}, settings, 1);
  // 1 cm at 0.5 m under water spans about 1.33 x 432 x 0.01 / 0.5 = 11.5
  // pixels; 10 % to 90 % of a linear ramp is 80 % of it.
  EXPECT_GE(edgeWidth(sharp), 1);
  EXPECT_LE(edgeWidth(sharp), 2);
  EXPECT_NEAR(edgeWidth(blurred), 0.8 * 11.5, 2.0);
}

TEST(Renderer, IsTheSameWhateverTheThreadsAndDiffersWithTheSeed) {
  const StereoRig rig = defaultRig();
  const EdgeScene scene;
  const RenderSettings settings;
  const WaterOptics water{{{0.4, 0.1, 0.2}}, {{0.4, 0.1, 0.2}}, {{0.02, 0.1, 0.1}}, MarineSnow{}};
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const cv::Mat3f a = renderImage(scene, water, rig.left, Exposure::still({}), settings, 7);
  omp_set_num_threads(std::max(2, threads));
  const cv::Mat3f b = renderImage(scene, water, rig.left, Exposure::still({}), settings, 7);
  omp_set_num_threads(threads);
  const cv::Mat3f c = renderImage(scene, water, rig.left, Exposure::still({}), settings, 8);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0);
}

TEST(Renderer, SensorNoiseIsNormalWithItsSigmaAndIndependentAcrossChannelsAndPixels) {
  const StereoRig rig = defaultRig();
  const EdgeScene scene;
  RenderSettings settings;
  settings.samples_per_axis = 1;
  const WaterOptics water{{{0.4, 0.1, 0.2}}, {{0.4, 0.1, 0.2}}, {{0.02, 0.1, 0.1}}, MarineSnow{}};
  settings.noise_sigma = 0;
  const cv::Mat3f clean = renderImage(scene, water, rig.left, Exposure::still({}), settings, 3);
  settings.noise_sigma = 0.01;
  const cv::Mat3f noisy = renderImage(scene, water, rig.left, Exposure::still({}), settings, 3);
  // The noise of every pixel and channel, in units of sigma.
  const cv::Mat3f noise = (noisy - clean) / settings.noise_sigma;
  const double count = static_cast<double>(noise.total());
  double sum[3] = {}, square[3] = {}, cross[3] = {}, beside = 0, beyond_three = 0;
  for (int v = 0; v < noise.rows; ++v) {
    for (int u = 0; u < noise.cols; ++u) {
      const cv::Vec3f& n = noise(v, u);
      for (int c = 0; c < 3; ++c) {
        sum[c] += n[c];
        square[c] += n[c] * n[c];
        cross[c] += n[c] * n[(c + 1) % 3];
        beyond_three += std::abs(n[c]) > 3;
      }
      if (u + 1 < noise.cols) beside += n[1] * noise(v, u + 1)[1];
    }
  }
  // 786432 values a channel: the standard errors of the mean and of a
  // correlation are about 0.0011, of the variance 0.0016.
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(sum[c] / count, 0, 0.006) << c;
    EXPECT_NEAR(square[c] / count, 1, 0.008) << c;
    EXPECT_NEAR(cross[c] / count, 0, 0.006) << c;
  }
  EXPECT_NEAR(beside / count, 0, 0.006);
  // A normal distribution's tails: 0.27 % beyond three sigma.
  EXPECT_NEAR(beyond_three / (3 * count), 0.0027, 0.0003);
}

// Nothing at all: every ray misses.
class EmptyScene : public Scene {
 public:
  std::optional<SurfaceSample> intersect(const Eigen::Vector3d&, const Eigen::Vector3d&) const override {
    return std::nullopt;
  }
};

TEST(Renderer, RaysThatMeetNothingSeeTheVeilingLightOrDarknessInClearAir) {
  const StereoRig rig = defaultRig();
  RenderSettings settings;
  settings.samples_per_axis = 1;
  settings.noise_sigma = 0;
  const cv::Mat3f air = renderImage(EmptyScene{}, WaterOptics{}, rig.left, Exposure::still({}), settings, 1);
  EXPECT_TRUE(cv::checkRange(air));  // no NaN
  EXPECT_EQ(cv::norm(air, cv::NORM_INF), 0);
  const WaterOptics water{{{0.4, 0.1, 0.2}}, {{0.4, 0.1, 0.2}}, {{0.02, 0.1, 0.1}}, MarineSnow{}};
  const cv::Mat3f veiled = renderImage(EmptyScene{}, water, rig.left, Exposure::still({}), settings, 1);
  // At the centre, where vignetting is nil, the full veiling light of green.
  EXPECT_NEAR(veiled(384, 512)[1], 0.1, 1e-3);
}

}  // namespace
}  // namespace hullmap
