// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>

#include "camera/camera_model.h"

namespace hullmap {

// How bright a surface point of albedo 1 appears, by the image formation
// of a vehicle that carries its lights beside its cameras (after Akkaynak
// and Treibitz 2018, without backscatter): the light spreads as 1/r^2
// over the distance r from the camera's centre to the point, is
// attenuated as exp(-beta 2r) on its way there and back, falls on the
// surface at the cosine of its incidence (Lambertian), and the image is
// brighter in its middle than at its edges by a flat field F: the beam
// centred on the optical axis and the lens' vignetting, together a
// function of the pixel's distance rho from the image's centre (over half
// its diagonal), log F = a1 rho^2 + a2 rho^4 + a3 rho^6, one for each
// camera of the rig. Linear intensity; images store it with a 2.2 gamma.
//   I = albedo * F(rho) * cos(incidence) * exp(-2 beta r) / r^2
// Per channel, in OpenCV's order (0 blue, 1 green, 2 red).
struct LightingModel {
  std::array<double, 3> attenuation_per_m{};                      // beta
  std::array<std::array<std::array<double, 3>, 3>, 2> flat_field{};  // [right 0, left 1][channel]: a1, a2, a3
  double reference_distance_m = 1;  // where a compensated texture shows its colours

  // The point's brightness as the camera records it (the formula above),
  // over the brightness of the same point on the axis at the reference
  // distance, squarely lit: what a compensated texture divides by, and
  // what relights it.
  double gain(int bgr, bool left_camera, const Eigen::Vector2d& pixel, const ImageSize& image, double distance_m,
              double cos_incidence) const;

  nlohmann::json toJson() const;
  // InputError naming `what` where the JSON is not one of toJson's.
  static LightingModel fromJson(const nlohmann::json& json, const std::string& what);
};

// The cosine of the angle at which light from the camera's centre meets a
// surface of `normal` (of any length, either side) at `point`, both in
// the camera frame.
double cosOfIncidence(const Eigen::Vector3d& normal, const Eigen::Vector3d& point);

// A pixel's distance from the image's centre over half its diagonal.
double radialPosition(const Eigen::Vector2d& pixel, const ImageSize& image);

// An 8-bit value as linear intensity (0 to 1), and back (rounded, clamped).
double linearIntensity(double stored);
double storedValue(double linear);

}  // namespace hullmap
