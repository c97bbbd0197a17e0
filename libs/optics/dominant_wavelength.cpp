// SPDX-License-Identifier: GPL-3.0-or-later
#include "optics/dominant_wavelength.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/atomic_file.h"
#include "core/csv.h"
#include "core/error.h"

namespace hullmap::optics {
namespace {

// The columns of a numeric CSV with a header line, by name.
std::map<std::string, std::vector<double>> readColumns(const std::string& path,
                                                       const std::vector<std::string>& wanted) {
  std::istringstream in(readFile(path));
  std::string line;
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> columns;
  for (int number = 1; std::getline(in, line); ++number) {
    if (isBlankOrComment(line)) continue;
    const std::vector<std::string> fields = splitCsvLine(line);
    if (header.empty()) {
      header = fields;
      for (const std::string& name : wanted) {
        if (std::find(header.begin(), header.end(), name) == header.end()) {
          throw InputError(path + ": line " + std::to_string(number) + ": the header has no column '" + name + "'");
        }
      }
      continue;
    }
    if (fields.size() != header.size()) {
      throw InputError(path + ": line " + std::to_string(number) + ": expected " +
                       std::to_string(header.size()) + " fields");
    }
    for (size_t i = 0; i < fields.size(); ++i) {
      const std::optional<double> value = parseDecimal(fields[i]);
      if (!value) {
        throw InputError(path + ": line " + std::to_string(number) + ": " + header[i] +
                         " is not a finite number: '" + fields[i] + "'");
      }
      // Responses, illuminants and attenuations are all non-negative.
      if (*value < 0 && header[i] != "wavelength_nm") {
        throw InputError(path + ": line " + std::to_string(number) + ": " + header[i] +
                         " must not be negative, got " + fields[i]);
      }
      // Sensors and light sources live between the near UV and the near
      // infrared; a wavelength far beyond is a mistake, and a huge one
      // would make the integration grid below endless.
      if (header[i] == "wavelength_nm" && !(*value >= 100 && *value <= 5000)) {
        throw InputError(path + ": line " + std::to_string(number) +
                         ": wavelength_nm must lie within 100 to 5000 nm, got " + fields[i]);
      }
      columns[header[i]].push_back(*value);
    }
  }
  if (columns.empty()) throw InputError(path + ": no samples");
  const std::vector<double>& wavelengths = columns["wavelength_nm"];
  for (size_t i = 1; i < wavelengths.size(); ++i) {
    if (!(wavelengths[i] > wavelengths[i - 1])) throw InputError(path + ": wavelength_nm must increase");
  }
  return columns;
}

// The largest value of a spectrum, or 1 where it has none above 0 (the
// caller then finds that no light reaches the channel).
double peakOf(const Spectrum& spectrum) {
  const double peak = spectrum.value.empty() ? 0.0 : *std::max_element(spectrum.value.begin(), spectrum.value.end());
  return peak > 0 ? peak : 1.0;
}

}  // namespace

double Spectrum::at(double nm) const {
  if (wavelength_nm.empty() || nm < wavelength_nm.front() || nm > wavelength_nm.back()) return 0.0;
  const size_t hi = std::max<size_t>(
      1, std::lower_bound(wavelength_nm.begin(), wavelength_nm.end(), nm) - wavelength_nm.begin());
  if (hi >= wavelength_nm.size()) return value.back();
  const double w = (nm - wavelength_nm[hi - 1]) / (wavelength_nm[hi] - wavelength_nm[hi - 1]);
  return (1 - w) * value[hi - 1] + w * value[hi];
}

SensorResponse readSensorResponseCsv(const std::string& path) {
  auto columns = readColumns(path, {"wavelength_nm", "red", "green", "blue"});
  SensorResponse response;
  for (Channel channel : kAllChannels) {
    response[channel] = Spectrum{columns["wavelength_nm"], columns[channelName(channel)]};
  }
  return response;
}

Spectrum readSpectrumCsv(const std::string& path, const std::string& column) {
  auto columns = readColumns(path, {"wavelength_nm", column});
  return Spectrum{columns["wavelength_nm"], columns[column]};
}

PerChannel<double> dominantWavelengths(const SensorResponse& response, const Spectrum* illuminant,
                                       const Spectrum* attenuation_per_m, double water_path_m) {
  PerChannel<double> result;
  for (Channel channel : kAllChannels) {
    const Spectrum& r = response[channel];
    if (r.wavelength_nm.empty()) throw InputError(std::string(channelName(channel)) + " response is empty");
    for (const Spectrum* weighting : {illuminant, attenuation_per_m}) {
      if (weighting && (weighting->wavelength_nm.front() > r.wavelength_nm.front() ||
                        weighting->wavelength_nm.back() < r.wavelength_nm.back())) {
        throw InputError(std::string(weighting == illuminant ? "the illuminant" : "the attenuation") +
                         " must cover the " + channelName(channel) + " response's wavelengths");
      }
    }
    // Response and illuminant are relative: only their shapes count. Each
    // is divided by its peak, so that values near the largest double (a
    // file in odd units) sum to finite numbers instead of infinity.
    const double response_peak = peakOf(r), illuminant_peak = illuminant ? peakOf(*illuminant) : 1.0;
    // Integrate on a 0.5 nm grid: finer than any published response curve.
    double weighted = 0, total = 0;
    for (double nm = r.wavelength_nm.front(); nm <= r.wavelength_nm.back(); nm += 0.5) {
      double weight = r.at(nm) / response_peak;
      if (illuminant) weight *= illuminant->at(nm) / illuminant_peak;
      if (attenuation_per_m) weight *= std::exp(-attenuation_per_m->at(nm) * water_path_m);
      weighted += nm * weight;
      total += weight;
    }
    if (!(total > 0)) {
      throw InputError(std::string("no light reaches the ") + channelName(channel) +
                       " channel: its response, the illuminant and the water path leave nothing");
    }
    result[channel] = weighted / total;
  }
  return result;
}

}  // namespace hullmap::optics
