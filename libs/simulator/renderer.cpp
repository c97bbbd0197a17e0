// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <vector>

#include "simulator/pose_lanes.h"
#include "simulator/procedural_noise.h"

namespace hullmap {
namespace {

// Unsigned 64-bit integers per lane, for hashing.
using LaneWords = std::uint64_t __attribute__((vector_size(kLanes * sizeof(std::uint64_t))));

// Two independent standard normal variates per lane from a hash of its key
// (Box-Muller's pair), so that noise does not depend on the order in which
// threads visit pixels.
void gaussiansFromHash(LaneWords keys, Lanes& first, Lanes& second) {
  const LaneWords a = mix64Each(keys), b = mix64Each(a);
  // 53 random bits each (below 2^53, so the conversion is exact); u1 in (0, 1], u2 in [0, 1).
  auto toLanes = [](LaneWords bits) { return __builtin_convertvector(reinterpret_cast<LaneIntegers>(bits), Lanes); };
  const Lanes u1 = (toLanes(a >> 11) + 1.0) * (1.0 / 9007199254740993.0);
  const Lanes u2 = toLanes(b >> 11) * (1.0 / 9007199254740992.0);
  const Lanes radius = sqrtLanes(-2 * logLanes(u1));
  Lanes sine, cosine;
  sinCosLanes(2 * M_PI * u2, sine, cosine);
  first = radius * cosine;
  second = radius * sine;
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

// Marine snow in front of the surfaces: a lane whose ray meets a particle
// before the surface it hit (or where it hit none) sees the particle.
// Most pixels have none near them, so that the test costs a table read.
void hitSnow(const SnowInView& snow, int v, const int (&pixel_of)[kLanes], const LaneVector3& origin,
             const LaneVector3& direction, LaneMask traced, Scene::LaneHits& hits) {
  for (int lane = 0; lane < kLanes; ++lane) {
    if (!traced[lane] || !snow.mayCover(pixel_of[lane], v)) continue;
    const std::optional<SurfaceSample> particle =
        snow.firstHit(pixel_of[lane], v, Eigen::Vector3d(origin.x[lane], origin.y[lane], origin.z[lane]),
                      Eigen::Vector3d(direction.x[lane], direction.y[lane], direction.z[lane]),
                      hits.hit[lane] ? hits.distance[lane] : INFINITY);
    if (particle) Scene::writeLane(lane, particle, hits);
  }
}

// What the lanes' rays bring to the pixel in one channel: the light the
// surface reflects and the water's veil, before vignetting.
Lanes shade(const Scene::LaneHits& hits, const PoseLanes& pose, Channel channel, const WaterOptics& water,
            const RenderSettings& settings) {
  // Backscatter builds up along the line of sight; a ray that meets
  // nothing sees the whole veiling light, or none in clear air.
  const double backscatter = water.backscatter_per_m[channel];
  const Lanes veiled = hits.hit ? 1 - expLanes(-backscatter * hits.distance) : broadcast(backscatter > 0 ? 1 : 0);
  const Lanes veil = water.veiling_light[channel] * veiled;
  if (!any(hits.hit)) return veil;
  // Lights beside the lens, their beam centred on the optical axis.
  const LaneVector3 to_light = pose.translation - hits.point;
  const Lanes light_distance = sqrtLanes(to_light.dot(to_light));
  const Lanes off_axis = lanesMax(Lanes{}, -pose.opticalAxis().dot(to_light) / light_distance);
  const Lanes incidence = lanesMax(Lanes{}, hits.normal.dot(to_light) / light_distance);
  Lanes beam = broadcast(1);
  for (int k = 0; k < settings.beam_exponent; ++k) beam *= off_axis;
  const Lanes reflected =
      hits.albedo[static_cast<int>(channel)] * settings.light_power * beam * incidence /
      (light_distance * light_distance) *
      expLanes(-water.direct_attenuation_per_m[channel] * (hits.distance + light_distance));
  return hits.hit ? veil + reflected : veil;
}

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
  // The samples' moments are `samples` strata of the exposure: the pose at each.
  std::vector<Eigen::Matrix3d> rotations;
  std::vector<Eigen::Vector3d> positions;
  for (int stratum = 0; stratum < (moving ? samples : 1); ++stratum) {
    const RigidTransform pose = moving ? poseDuringExposure(exposure, (stratum + 0.5) / samples) : exposure.open;
    rotations.push_back(pose.rotation.toRotationMatrix());
    positions.push_back(pose.translation);
  }
  const PoseLanes still_pose = PoseLanes::uniform(rotations[0], positions[0]);
  scene.prepareFor(probeRays(camera, exposure, moving));
  const SnowInView snow(water.marine_snow, camera, exposure.open, exposure.close);
#pragma omp parallel
  {
    std::vector<double> sums;  // the row's pixels, three channels each
#pragma omp for schedule(dynamic, 4)
    for (int v = 0; v < size.height; ++v) {
      sums.assign(3 * static_cast<size_t>(size.width), 0.0);
      auto pixelKey = [&](int u) {
        return seed ^ (static_cast<std::uint64_t>(v) << 32 | static_cast<std::uint64_t>(u));
      };
      // The row's samples, pixel by pixel, a lane each: the direction in air
      // behind the port (undistorted once, shared by the three channels)
      // and the camera's pose at the sample's moment.
      const int row_samples = size.width * samples;
      for (int first = 0; first < row_samples; first += kLanes) {
        LaneVector3 in_air{};
        LaneMask in_view{};
        // The camera's pose at each lane's moment of the exposure; without
        // motion blur every sample sees the pose at the shutter's opening.
        PoseLanes pose = still_pose;
        int pixel_of[kLanes] = {};
        for (int lane = 0; lane < kLanes && first + lane < row_samples; ++lane) {
          const int u = (first + lane) / samples, k = (first + lane) % samples;
          pixel_of[lane] = u;
          // Stratified positions inside the pixel, centred on (u, v); the
          // moments of the exposure are the same strata, shuffled per pixel
          // so that position and time do not correlate.
          const Eigen::Vector2d position(u - 0.5 + (k % n + 0.5) / n, v - 0.5 + (k / n + 0.5) / n);
          if (!size.contains(position.x(), position.y())) continue;
          const std::optional<Eigen::Vector3d> direction = camera.lens().backprojectToDirection(position);
          if (!direction) continue;
          in_view[lane] = -1;
          in_air.x[lane] = direction->x();
          in_air.y[lane] = direction->y();
          in_air.z[lane] = direction->z();
          if (moving) {
            const int time_shift = static_cast<int>(mix64(pixelKey(u)) % samples);
            const int stratum = (k * time_stride + time_shift) % samples;
            pose.setLane(lane, rotations[stratum], positions[stratum]);
          }
        }
        if (!any(in_view)) continue;
        for (Channel channel : kAllChannels) {
          LaneVector3 origin, direction;
          // No ray past the port's rim or on total internal reflection: dark.
          const LaneMask traced = in_view & camera.raysThroughPort(in_air, channel, origin, direction);
          if (!any(traced)) continue;
          const LaneVector3 world_origin = pose * origin, world_direction = pose.rotate(direction);
          Scene::LaneHits hits = scene.intersectLanes(world_origin, world_direction, traced);
          hitSnow(snow, v, pixel_of, world_origin, world_direction, traced, hits);
          // The lens' natural vignetting, cos^4 of the angle off its axis.
          const Lanes values = shade(hits, pose, channel, water, settings) * in_air.z * in_air.z * in_air.z * in_air.z;
          for (int lane = 0; lane < kLanes; ++lane) {
            if (traced[lane]) sums[3 * pixel_of[lane] + static_cast<int>(channel)] += values[lane];
          }
        }
      }
      // Sensor noise: red and green from one pair of variates, blue from a
      // second, for a lane's worth of pixels at once.
      for (int first = 0; first < size.width; first += kLanes) {
        LaneWords keys{};
        for (int lane = 0; lane < kLanes; ++lane) keys[lane] = pixelKey(first + lane) * 3;
        Lanes noise[3], unused;
        gaussiansFromHash(keys, noise[0], noise[1]);
        gaussiansFromHash(keys + 2, noise[2], unused);
        for (int lane = 0; lane < kLanes && first + lane < size.width; ++lane) {
          const int u = first + lane;
          cv::Vec3f& pixel = image(v, u);
          for (int c = 0; c < 3; ++c) {
            pixel[c] = static_cast<float>(sums[3 * u + c] / samples + settings.noise_sigma * noise[c][lane]);
          }
        }
      }
    }
  }
  return image;
}

}  // namespace hullmap
