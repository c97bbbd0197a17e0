// SPDX-License-Identifier: GPL-3.0-or-later
#include "radiometry/lighting_model.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace hullmap {
namespace {

constexpr double kGamma = 2.2;  // the display gamma images are stored with (the simulator's; sRGB's is close)
const char* const kChannelNames[3] = {"blue", "green", "red"};

}  // namespace

double cosOfIncidence(const Eigen::Vector3d& normal, const Eigen::Vector3d& point) {
  return std::abs(normal.dot(point)) / (normal.norm() * point.norm());
}

double radialPosition(const Eigen::Vector2d& pixel, const ImageSize& image) {
  const Eigen::Vector2d centre(0.5 * (image.width - 1), 0.5 * (image.height - 1));
  return (pixel - centre).norm() / centre.norm();
}

double linearIntensity(double stored) { return std::pow(std::max(0.0, stored) / 255.0, kGamma); }

double storedValue(double linear) {
  return std::clamp(std::round(255.0 * std::pow(std::max(0.0, linear), 1 / kGamma)), 0.0, 255.0);
}

double LightingModel::gain(int bgr, bool left_camera, const Eigen::Vector2d& pixel, const ImageSize& image,
                           double distance_m, double cos_incidence) const {
  const double rho2 = std::pow(radialPosition(pixel, image), 2);
  const auto& a = flat_field[left_camera ? 1 : 0][bgr];
  const double log_flat_field = rho2 * (a[0] + rho2 * (a[1] + rho2 * a[2]));
  const double beta = attenuation_per_m[bgr], r0 = reference_distance_m;
  return std::exp(log_flat_field - 2 * beta * (distance_m - r0)) * cos_incidence * (r0 * r0) / (distance_m * distance_m);
}

nlohmann::json LightingModel::toJson() const {
  nlohmann::json json = {{"model", "I = albedo F(rho) cos(incidence) exp(-2 beta r) / r^2, log F = a1 rho^2 + a2 rho^4 + a3 rho^6"},
                         {"reference_distance_m", reference_distance_m}};
  for (int c = 0; c < 3; ++c) {
    json["attenuation_per_m"][kChannelNames[c]] = attenuation_per_m[c];
    json["flat_field"]["left"][kChannelNames[c]] = flat_field[1][c];
    json["flat_field"]["right"][kChannelNames[c]] = flat_field[0][c];
  }
  return json;
}

LightingModel LightingModel::fromJson(const nlohmann::json& json, const std::string& what) {
  LightingModel model;
  try {
    model.reference_distance_m = json.at("reference_distance_m").get<double>();
    for (int c = 0; c < 3; ++c) {
      model.attenuation_per_m[c] = json.at("attenuation_per_m").at(kChannelNames[c]).get<double>();
      model.flat_field[1][c] = json.at("flat_field").at("left").at(kChannelNames[c]).get<std::array<double, 3>>();
      model.flat_field[0][c] = json.at("flat_field").at("right").at(kChannelNames[c]).get<std::array<double, 3>>();
    }
  } catch (const nlohmann::json::exception& error) {
    throw InputError(what + ": not a lighting model (" + error.what() + ")");
  }
  if (!(model.reference_distance_m > 0)) throw InputError(what + ": a lighting model's reference distance must be positive");
  return model;
}

}  // namespace hullmap
