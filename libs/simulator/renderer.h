// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "camera/refractive_camera.h"
#include "simulator/marine_snow.h"
#include "simulator/scene.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// Light in the water, in the form of Akkaynak & Treibitz 2018 ("A revised
// underwater image formation model"): the signal reflected by the hull
// decays as exp(-beta_D z) over its path z, and backscatter builds up as
// B_inf (1 - exp(-beta_B z)) along the line of sight, both per channel.
// Marine snow (marine_snow.h), the particles large enough to be seen one by
// one, is traced as surfaces in the water. All zero: clear air.
struct WaterOptics {
  PerChannel<double> direct_attenuation_per_m;  // beta_D
  PerChannel<double> backscatter_per_m;         // beta_B
  PerChannel<double> veiling_light;             // B_inf, in image units 0 to 1
  MarineSnow marine_snow;
};

struct RenderSettings {
  int samples_per_axis = 2;   // anti-aliasing: samples_per_axis^2 rays per pixel and channel
  double light_power = 0.4;   // the vehicle lights' irradiance at 1 m on the optical axis, image units
  int beam_exponent = 2;      // the lights' beam falls off as cos^beam_exponent off the optical axis
  double noise_sigma = 0.01;  // sensor noise, image units
};

// Where the camera is while the shutter is open: at `open` when it opens
// and at `close` when it closes. Equal poses: no motion blur.
struct Exposure {
  RigidTransform open, close;
  static Exposure still(const RigidTransform& world_from_camera) { return {world_from_camera, world_from_camera}; }
};

// One camera image of a scene, traced exactly through the port for each
// colour channel at its own refractive indices (so the port's chromatic
// aberration and distance-dependent distortion appear), each sample at its
// own moment of the exposure (motion blur), lit by lights at the camera,
// attenuated and veiled by the water, its marine snow in front of the
// surfaces, darkened by the lens' cos^4
// vignetting and given Gaussian sensor noise. Linear intensity, channels in
// Channel order (red, green, blue), unclamped. Deterministic for a frame
// seed, whatever the threads.
cv::Mat3f renderImage(const Scene& scene, const WaterOptics& water, const RefractiveCamera& camera,
                      const Exposure& exposure, const RenderSettings& settings, std::uint64_t frame_seed);

}  // namespace hullmap
