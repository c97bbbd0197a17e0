// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "camera/channel.h"
#include "simulator/renderer.h"

namespace hullmap {

// The water types of Jerlov's classification: oceanic I, IA, IB, II, III
// and coastal 1C, 3C, 5C, 7C, 9C, from the clearest to the most turbid.
std::vector<std::string> jerlovWaterTypes();

// The diffuse attenuation coefficient K_d (1/m) of a Jerlov water type at a
// wavelength in 450 to 600 nm, linear between the tabulated wavelengths.
// InputError for an unknown type or a wavelength outside the table.
double jerlovDiffuseAttenuation(const std::string& type, double wavelength_nm);

// The water of a Jerlov type for channels of the given wavelengths, in the
// form of Akkaynak & Treibitz 2018: the direct-signal attenuation beta_D is
// Jerlov's K_d, the usual stand-in for it (the two differ, as that paper
// shows, with the sensor and range); the backscatter coefficient beta_B is
// taken equal to beta_D and the veiling light is blue-green and brighter
// in more turbid water: both assumptions, since no table gives
// backscatter per Jerlov type.
WaterOptics jerlovWater(const std::string& type, const PerChannel<double>& wavelengths_nm);

}  // namespace hullmap
