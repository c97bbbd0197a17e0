// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/jerlov_water.h"

#include <array>
#include <sstream>

#include "core/error.h"

namespace hullmap {
namespace {

struct WaterType {
  const char* name;
  std::array<double, 5> kd_per_m;  // at kWavelengthsNm
  double veiling_light;            // B_inf of the green channel, image units (an assumption)
};

constexpr std::array<double, 5> kWavelengthsNm = {450, 475, 525, 550, 600};

// K_d from Jerlov 1976, Marine Optics (2nd ed.), Table XXVII, p. 135,
// converted from the book's 1/(100 m) to 1/m, as transcribed alike in two
// public sources (OpticalRS, Const.py; photic, model/jerlov.c).
constexpr std::array<WaterType, 10> kTypes = {{
    {"I", {0.019, 0.018, 0.043, 0.063, 0.235}, 0.02},
    {"IA", {0.026, 0.025, 0.048, 0.067, 0.240}, 0.03},
    {"IB", {0.036, 0.033, 0.054, 0.072, 0.245}, 0.04},
    {"II", {0.068, 0.062, 0.076, 0.089, 0.260}, 0.05},
    {"III", {0.135, 0.116, 0.116, 0.120, 0.295}, 0.06},
    {"1C", {0.25, 0.17, 0.13, 0.12, 0.30}, 0.08},
    {"3C", {0.39, 0.29, 0.20, 0.19, 0.33}, 0.10},
    {"5C", {0.56, 0.43, 0.31, 0.30, 0.40}, 0.12},
    {"7C", {0.89, 0.71, 0.49, 0.46, 0.48}, 0.14},
    {"9C", {1.6, 1.23, 0.78, 0.63, 0.60}, 0.16},
}};

const WaterType& typeNamed(const std::string& name) {
  for (const WaterType& type : kTypes) {
    if (name == type.name) return type;
  }
  std::ostringstream known;
  for (const WaterType& type : kTypes) known << (&type == &kTypes[0] ? "" : ", ") << type.name;
  throw InputError("unknown Jerlov water type '" + name + "' (" + known.str() + ")");
}

}  // namespace

std::vector<std::string> jerlovWaterTypes() {
  std::vector<std::string> names;
  for (const WaterType& type : kTypes) names.push_back(type.name);
  return names;
}

double jerlovDiffuseAttenuation(const std::string& name, double wavelength_nm) {
  const WaterType& type = typeNamed(name);
  if (!(wavelength_nm >= kWavelengthsNm.front() && wavelength_nm <= kWavelengthsNm.back())) {
    std::ostringstream message;
    message << "wavelength " << wavelength_nm << " nm lies outside the Jerlov table (450 to 600 nm)";
    throw InputError(message.str());
  }
  size_t k = 0;
  while (wavelength_nm > kWavelengthsNm[k + 1]) ++k;
  const double f = (wavelength_nm - kWavelengthsNm[k]) / (kWavelengthsNm[k + 1] - kWavelengthsNm[k]);
  return (1 - f) * type.kd_per_m[k] + f * type.kd_per_m[k + 1];
}

WaterOptics jerlovWater(const std::string& name, const PerChannel<double>& wavelengths_nm) {
  const WaterType& type = typeNamed(name);
  WaterOptics water;
  for (Channel channel : kAllChannels) {
    water.direct_attenuation_per_m[channel] = jerlovDiffuseAttenuation(name, wavelengths_nm[channel]);
  }
  water.backscatter_per_m = water.direct_attenuation_per_m;
  // Red is absorbed before it can scatter back: the veil is blue-green.
  water.veiling_light[Channel::kRed] = 0.2 * type.veiling_light;
  water.veiling_light[Channel::kGreen] = type.veiling_light;
  water.veiling_light[Channel::kBlue] = 0.9 * type.veiling_light;
  return water;
}

}  // namespace hullmap
