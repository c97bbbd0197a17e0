// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/refractive_stereo.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "core/error.h"
#include "rig/default_rig.h"
#include "simulator/image_encoding.h"
#include "simulator/renderer.h"
#include "support/rig_variants.h"

namespace hullmap {
namespace {

// A plane (left camera frame = world) painted with a random texture of
// blotches from a few millimetres to a few centimetres across (blurred
// noise on a 0.5 mm grid, 2 m square, sampled bilinearly), lit evenly.
class TexturedPlane : public Scene {
 public:
  static constexpr double kTexelM = 0.0005;
  static constexpr int kTexels = 4000;

  TexturedPlane(double distance_m, double tilt_deg) : distance_(distance_m) {
    const double tilt = tilt_deg * M_PI / 180;
    normal_ = Eigen::Vector3d(std::sin(tilt), 0, -std::cos(tilt));  // facing the cameras
    cv::Mat1f fine(kTexels, kTexels), coarse(kTexels / 16, kTexels / 16);
    cv::theRNG().state = 3;
    cv::randn(fine, 0, 1);
    cv::randn(coarse, 0, 1);
    cv::GaussianBlur(fine, fine, cv::Size(0, 0), 3);  // 1.5 mm blotches
    cv::resize(coarse, coarse, fine.size(), 0, 0, cv::INTER_CUBIC);
    texture_ = 0.5f + 2.5f * fine + 0.15f * coarse;
  }
  std::optional<SurfaceSample> intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const override {
    const Eigen::Vector3d on_plane(0, 0, distance_);
    const double along = (on_plane - origin).dot(normal_) / direction.dot(normal_);
    if (!(along > 0)) return std::nullopt;
    const Eigen::Vector3d point = origin + along * direction;
    const double u = point.x() / kTexelM + kTexels / 2, v = point.y() / kTexelM + kTexels / 2;
    if (u < 0 || v < 0 || u >= kTexels - 1 || v >= kTexels - 1) return std::nullopt;
    const int i = static_cast<int>(u), j = static_cast<int>(v);
    const float fu = static_cast<float>(u - i), fv = static_cast<float>(v - j);
    const float value = (1 - fv) * ((1 - fu) * texture_(j, i) + fu * texture_(j, i + 1)) +
                        fv * ((1 - fu) * texture_(j + 1, i) + fu * texture_(j + 1, i + 1));
    return SurfaceSample{along, point, normal_, Eigen::Vector3f::Constant(std::clamp(value, 0.05f, 0.95f))};
  }
  // The depth (camera z) of the plane along a ray.
  std::optional<double> depthAlong(const Ray& ray) const {
    const std::optional<SurfaceSample> hit = intersect(ray.origin, ray.direction);
    if (!hit) return std::nullopt;
    return hit->point.z();
  }

 private:
  double distance_;
  Eigen::Vector3d normal_;
  cv::Mat1f texture_;
};

cv::Mat render(const TexturedPlane& plane, const RefractiveCamera& camera, const RigidTransform& world_from_camera,
               std::uint64_t seed) {
  RenderSettings settings;
  settings.samples_per_axis = 2;
  settings.beam_exponent = 0;
  settings.light_power = 0.25;
  settings.noise_sigma = 0.005;
  return encodeImage(renderImage(plane, WaterOptics{}, camera, Exposure::still(world_from_camera), settings, seed),
                     ImageEncoding::kRgb, 8);
}

struct PlaneCase {
  const char* name;
  bool tilted_ports;
  double distance_m, plane_tilt_deg;
};
void PrintTo(const PlaneCase& c, std::ostream* out) { *out << c.name; }

// The relative depth errors (sorted) of the estimated pixels in the image
// centre, every second pixel, against the plane's depth along each pixel's
// ray; `centre_pixels` counts the pixels looked at.
void centreDepthErrors(const StereoRig& rig, const TexturedPlane& plane, const cv::Mat1f& depth,
                       std::vector<double>& errors, int& centre_pixels) {
  errors.clear();
  centre_pixels = 0;
  for (int v = 234; v < 534; v += 2) {
    for (int u = 312; u < 712; u += 2) {
      ++centre_pixels;
      if (!(depth(v, u) > 0)) continue;
      const std::optional<Ray> ray = rig.left.backproject(Eigen::Vector2d(u, v), Channel::kGreen);
      ASSERT_TRUE(ray);
      errors.push_back(std::abs(depth(v, u) / *plane.depthAlong(*ray) - 1));
    }
  }
  std::sort(errors.begin(), errors.end());
}

class PlaneDepth : public ::testing::TestWithParam<PlaneCase> {};

// Planes at known distances, rendered through the exact model: in the
// image centre the depth is recovered within 0.5 % (median), for straight
// and tilted ports, near the reference distance and far from it.
TEST_P(PlaneDepth, RecoversSimulatedPlanesWithinHalfAPercentInTheCentre) {
  const PlaneCase& c = GetParam();
  const StereoRig rig = c.tilted_ports ? testing_support::defaultRigWithTiltedPorts(3, 2, 0.005, 0.005) : defaultRig();
  const TexturedPlane plane(c.distance_m, c.plane_tilt_deg);
  const cv::Mat left = render(plane, rig.left, RigidTransform{}, 1);
  const cv::Mat right = render(plane, rig.right, rig.right_from_left.inverse(), 2);
  const RefractiveStereo stereo(rig);
  const StereoDepth result = stereo.compute(left, right);
  std::vector<double> errors;
  int centre_pixels = 0;
  ASSERT_NO_FATAL_FAILURE(centreDepthErrors(rig, plane, result.depth, errors, centre_pixels));
  const double completeness = static_cast<double>(errors.size()) / centre_pixels;
  ASSERT_FALSE(errors.empty());
  std::printf("%s: centre completeness %.3f, median error %.4f %%, 90th percentile %.4f %%\n", c.name, completeness,
              100 * errors[errors.size() / 2], 100 * errors[errors.size() * 9 / 10]);
  EXPECT_GT(completeness, 0.8);
  EXPECT_LT(errors[errors.size() / 2], 0.005);
}

INSTANTIATE_TEST_SUITE_P(Planes, PlaneDepth,
                         ::testing::Values(PlaneCase{"straight_near", false, 0.6, 0},
                                           PlaneCase{"straight_far_tilted_plane", false, 1.5, 20},
                                           PlaneCase{"tilted_ports", true, 0.8, 0}),
                         [](const ::testing::TestParamInfo<PlaneCase>& info) { return std::string(info.param.name); });

// The sub-pixel alignment along the curves, behind tilted ports (bends of
// up to 2 px): the median error in the centre falls against the matcher's
// own V fit, with every match kept.
TEST(RefractiveStereo, SubpixelAlignmentLowersTheErrorAlongTheCurves) {
  const StereoRig rig = testing_support::defaultRigWithTiltedPorts(3, 2, 0.005, 0.005);
  const TexturedPlane plane(0.8, 10);
  const cv::Mat left = render(plane, rig.left, RigidTransform{}, 1);
  const cv::Mat right = render(plane, rig.right, rig.right_from_left.inverse(), 2);
  std::vector<double> matcher, aligned;
  int centre_pixels = 0;
  for (const bool refine : {false, true}) {
    RefractiveStereoOptions options;
    options.refinement.enabled = refine;
    const StereoDepth result = RefractiveStereo(rig, options).compute(left, right);
    ASSERT_NO_FATAL_FAILURE(centreDepthErrors(rig, plane, result.depth, refine ? aligned : matcher, centre_pixels));
  }
  ASSERT_FALSE(matcher.empty());
  std::printf("median error in the centre: matcher %.4f %%, aligned %.4f %%\n", 100 * matcher[matcher.size() / 2],
              100 * aligned[aligned.size() / 2]);
  EXPECT_EQ(aligned.size(), matcher.size());
  EXPECT_LT(aligned[aligned.size() / 2], 0.5 * matcher[matcher.size() / 2]);
}

TEST(RefractiveStereo, NamesImagesOfTheWrongSize) {
  const RefractiveStereo stereo(defaultRig());
  const cv::Mat small(480, 640, CV_8UC3, cv::Scalar::all(0));
  EXPECT_THROW(stereo.compute(small, small), InputError);
  RefractiveStereoOptions backwards;
  backwards.min_depth_m = 2;
  backwards.max_depth_m = 1;
  EXPECT_THROW(RefractiveStereo(defaultRig(), backwards), InputError);
}

}  // namespace
}  // namespace hullmap
