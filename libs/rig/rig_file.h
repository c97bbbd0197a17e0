// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>
#include <string>

#include "core/atomic_file.h"
#include "optics/environment.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// The environment a rig file may give instead of explicit media, and the
// channel wavelengths its indices are computed at.
struct RigOptics {
  optics::Environment environment;
  PerChannel<double> wavelengths_nm = optics::defaultBayerWavelengths();
};

struct LoadedRig {
  StereoRig rig;
  std::optional<RigOptics> optics;  // when the media came from an environment
  optics::Warnings warnings;        // e.g. a temperature outside a formula's range
  // The file's "calibration" section (JSON text, empty if none): how the
  // rig was calibrated, its uncertainties and residuals. A record for
  // people and later calibrations; nothing in it changes the model.
  std::string calibration_json;
};

// Rig files: JSON, "format": "hullmap-rig/1", documented in the README.
// Every field is validated; an error names the file, the field's path
// (for example cameras.left.port.normal) and what is wrong with it.
LoadedRig parseRigJson(const std::string& text, const std::string& source_name);
LoadedRig readRigFile(const std::string& path);

// "default" is the built-in rig (default_rig.h); anything else a rig file.
LoadedRig loadRigWithOptics(const std::string& spec);
StereoRig loadRig(const std::string& spec);

// The rig as a rig file (ports written per camera); with `optics`, its
// environment instead of the media numbers.
// With `calibration_json` (a JSON object's text), its "calibration" section.
std::string rigToJson(const StereoRig& rig, const std::optional<RigOptics>& optics = std::nullopt,
                      const std::string& calibration_json = "");
void writeRigFile(const StereoRig& rig, const std::string& path,
                  const std::optional<RigOptics>& optics = std::nullopt,
                  ExistingFile existing = ExistingFile::kReplace, const std::string& calibration_json = "");

}  // namespace hullmap
