// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "simulator/procedural_noise.h"

namespace hullmap {
namespace {

// A standard normal variate from a hash (Box-Muller), so that noise does
// not depend on the order in which threads visit pixels.
double gaussianFromHash(std::uint64_t key) {
  const std::uint64_t a = mix64(key), b = mix64(a);
  const double u1 = ((a >> 11) + 1.0) * (1.0 / 9007199254740993.0);
  const double u2 = (b >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

// The camera's pose at fraction `time` (0 to 1) of the exposure: position
// linear, orientation spherically interpolated (the motion over a few
// milliseconds is that short).
RigidTransform poseDuringExposure(const Exposure& exposure, double time) {
  RigidTransform pose;
  pose.rotation = exposure.open.rotation.slerp(time, exposure.close.rotation);
  pose.translation = (1 - time) * exposure.open.translation + time * exposure.close.translation;
  return pose;
}

// One sample of a pixel: its position on the image, its direction in air
// behind the port (undistorted once, shared by the three channels), and
// the camera pose at its moment of the exposure.
struct PixelSample {
  std::optional<Eigen::Vector3d> in_air;
  RigidTransform world_from_camera;
};

// Rays spread over the image (every kProbeSpacing pixels, green, at the
// exposure's ends), for Scene::prepareFor.
std::vector<Scene::ProbeRay> probeRays(const RefractiveCamera& camera, const Exposure& exposure, bool moving) {
  constexpr int kProbeSpacing = 8;  // a few millimetres on the hull: far less than a tile of the atlas
  const ImageSize& size = camera.imageSize();
  std::vector<Scene::ProbeRay> probes;
  for (int v = 0; v < size.height; v += kProbeSpacing) {
    for (int u = 0; u < size.width; u += kProbeSpacing) {
      const std::optional<Eigen::Vector3d> in_air = camera.lens().backprojectToDirection(Eigen::Vector2d(u, v));
      if (!in_air) continue;
      const std::optional<Ray> ray = camera.rayThroughPort(*in_air, Channel::kGreen);
      if (!ray) continue;
      for (const RigidTransform* pose : {&exposure.open, &exposure.close}) {
        probes.push_back({*pose * ray->origin, pose->rotation * ray->direction});
        if (!moving) break;
      }
    }
  }
  return probes;
}

}  // namespace

cv::Mat3f renderImage(const Scene& scene, const WaterOptics& water, const RefractiveCamera& camera,
                      const Exposure& exposure, const RenderSettings& settings, std::uint64_t frame_seed) {
  const ImageSize& size = camera.imageSize();
  cv::Mat3f image(size.height, size.width);
  const int n = std::max(1, settings.samples_per_axis);
  const int samples = n * n;
  const bool moving = !exposure.open.translation.isApprox(exposure.close.translation, 0) ||
                      !exposure.open.rotation.isApprox(exposure.close.rotation, 0);
  const std::uint64_t seed = mix64(frame_seed * 0x2545f4914f6cdd1dULL);
  // Sample k's moment is stratum (k * time_stride + shift) mod samples: a
  // permutation, since the stride shares no factor with the count.
  int time_stride = 7;
  while (std::gcd(time_stride, samples) != 1) time_stride += 2;
  scene.prepareFor(probeRays(camera, exposure, moving));
#pragma omp parallel
  {
    std::vector<PixelSample> pixel_samples(samples);
#pragma omp for schedule(dynamic, 4)
    for (int v = 0; v < size.height; ++v) {
      for (int u = 0; u < size.width; ++u) {
        const std::uint64_t pixel_key = seed ^ (static_cast<std::uint64_t>(v) << 32 | static_cast<std::uint64_t>(u));
        // Stratified positions inside the pixel, centred on (u, v); the
        // moments of the exposure are the same strata, shuffled per pixel
        // so that position and time do not correlate.
        const int time_shift = static_cast<int>(mix64(pixel_key) % samples);
        for (int k = 0; k < samples; ++k) {
          const Eigen::Vector2d position(u - 0.5 + (k % n + 0.5) / n, v - 0.5 + (k / n + 0.5) / n);
          PixelSample& sample = pixel_samples[k];
          sample.in_air = size.contains(position.x(), position.y())
                              ? camera.lens().backprojectToDirection(position)
                              : std::nullopt;
          sample.world_from_camera =
              moving ? poseDuringExposure(exposure, ((k * time_stride + time_shift) % samples + 0.5) / samples)
                     : exposure.open;
        }
        cv::Vec3f& pixel = image(v, u);
        for (Channel channel : kAllChannels) {
          const int c = static_cast<int>(channel);
          double sum = 0;
          for (const PixelSample& sample : pixel_samples) {
            if (!sample.in_air) continue;
            const std::optional<Ray> ray = camera.rayThroughPort(*sample.in_air, channel);
            if (!ray) continue;  // the port's rim or total internal reflection: dark
            const RigidTransform& pose = sample.world_from_camera;
            const Eigen::Vector3d origin = pose * ray->origin;
            const Eigen::Vector3d direction = pose.rotation * ray->direction;
            const std::optional<SurfaceSample> hit = scene.intersect(origin, direction);
            // Backscatter builds up along the line of sight; a ray that meets
            // nothing sees the whole veiling light, or none in clear air.
            const double backscatter = water.backscatter_per_m[channel];
            const double veiled = hit ? 1 - std::exp(-backscatter * hit->distance) : (backscatter > 0 ? 1.0 : 0.0);
            double value = water.veiling_light[channel] * veiled;
            if (hit) {
              // Lights beside the lens, their beam centred on the optical axis.
              const Eigen::Vector3d to_light = pose.translation - hit->point;
              const double light_distance = to_light.norm();
              const Eigen::Vector3d axis = pose.rotation * Eigen::Vector3d::UnitZ();
              const double off_axis = std::max(0.0, -axis.dot(to_light) / light_distance);
              const double incidence = std::max(0.0, hit->normal.dot(to_light) / light_distance);
              double beam = 1;
              for (int k = 0; k < settings.beam_exponent; ++k) beam *= off_axis;
              value += hit->albedo[c] * settings.light_power * beam * incidence /
                       (light_distance * light_distance) *
                       std::exp(-water.direct_attenuation_per_m[channel] * (hit->distance + light_distance));
            }
            // The lens' natural vignetting, cos^4 of the angle off its axis.
            const double cos_air = sample.in_air->z();
            sum += value * cos_air * cos_air * cos_air * cos_air;
          }
          const double noise = settings.noise_sigma * gaussianFromHash(pixel_key * 3 + c);
          pixel[c] = static_cast<float>(sum / samples + noise);
        }
      }
    }
  }
  return image;
}

}  // namespace hullmap
