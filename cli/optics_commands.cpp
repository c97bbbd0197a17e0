// SPDX-License-Identifier: GPL-3.0-or-later
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "chromatic_aberration.h"
#include "commands.h"
#include "core/error.h"
#include "core/output_check.h"
#include "environment_spec.h"
#include "number_checks.h"
#include "optics/ctd_log.h"
#include "optics/dominant_wavelength.h"
#include "rig/rig_file.h"
#include "sensitivity.h"

namespace hullmap::cli {
namespace {

void printIndex(double index, const optics::Warnings& warnings) {
  printWarnings(warnings);
  std::printf("%.9f\n", index);
}

void addWaterCommand(CLI::App& optics_app) {
  struct Options {
    double temperature_c = 0, salinity_psu = 0, pressure_dbar = 0, wavelength_nm = 0;
    std::string model = "millard-seaver";
  };
  auto o = std::make_shared<Options>();
  CLI::App* water = optics_app.add_subcommand(
      "water",
      "refractive index of seawater relative to air (Millard & Seaver 1990, or Quan & Fry 1995).\n\n"
      "Example:\n  hullmap optics water --temperature-c 20 --salinity-psu 0 --pressure-dbar 0 "
      "--wavelength-nm 589.3");
  water->add_option("--temperature-c", o->temperature_c, "water temperature, degC")->required()->check(finiteNumber());
  water->add_option("--salinity-psu", o->salinity_psu, "practical salinity")->required()->check(finiteNumber());
  water->add_option("--pressure-dbar", o->pressure_dbar, "sea pressure (0 at the surface), dbar")->required()->check(finiteNumber());
  water->add_option("--wavelength-nm", o->wavelength_nm, "wavelength in air, nm")->required()->check(finiteNumber());
  water->add_option("--model", o->model, "formula")
      ->check(CLI::IsMember({"millard-seaver", "quan-fry"}))
      ->capture_default_str();
  water->callback([o] {
    optics::Warnings warnings;
    const double index = optics::seawaterIndexRelativeToAir(
        {o->temperature_c, o->salinity_psu, o->pressure_dbar}, o->wavelength_nm,
        *optics::seawaterModelFromName(o->model), &warnings);
    printIndex(index, warnings);
  });
}

void addAirCommand(CLI::App& optics_app) {
  auto air = std::make_shared<optics::AirState>();
  auto wavelength_nm = std::make_shared<double>(0);
  CLI::App* command = optics_app.add_subcommand(
      "air",
      "absolute refractive index of air (Ciddor 1996), e.g. inside the housing.\n\n"
      "Example:\n  hullmap optics air --temperature-c 20 --pressure-pa 101325 --relative-humidity 0.5 "
      "--co2-ppm 450 --wavelength-nm 633");
  command->add_option("--temperature-c", air->temperature_c, "air temperature, degC")->required()->check(finiteNumber());
  command->add_option("--pressure-pa", air->pressure_pa, "air pressure, Pa")->required()->check(finiteNumber());
  command->add_option("--relative-humidity", air->relative_humidity, "relative humidity, 0 to 1")->required()->check(finiteNumber());
  command->add_option("--co2-ppm", air->co2_ppm, "CO2 mole fraction, ppm")->required()->check(finiteNumber());
  command->add_option("--wavelength-nm", *wavelength_nm, "wavelength, nm")->required()->check(finiteNumber());
  command->callback([air, wavelength_nm] {
    optics::Warnings warnings;
    const double index = optics::airIndexCiddor1996(*air, *wavelength_nm, &warnings);
    printIndex(index, warnings);
  });
}

void addMaterialCommand(CLI::App& optics_app) {
  struct Options {
    std::string material;
    double wavelength_nm = 0, temperature_c = 20;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = optics_app.add_subcommand(
      "material",
      "refractive index of a port material relative to air (PMMA, polycarbonate: Sultanova et al. "
      "2009; BK7: Schott; sapphire, ordinary ray: Malitson & Dodge 1972).\n\n"
      "Example:\n  hullmap optics material pmma --wavelength-nm 530 --temperature-c 12");
  command->add_option("material", o->material, "pmma, polycarbonate, bk7 or sapphire")
      ->required()
      ->check(CLI::IsMember({"pmma", "polycarbonate", "bk7", "sapphire"}));
  command->add_option("--wavelength-nm", o->wavelength_nm, "wavelength, nm")->required()->check(finiteNumber());
  command->add_option("--temperature-c", o->temperature_c, "material temperature, degC")
      ->check(finiteNumber())
      ->capture_default_str();
  command->callback([o] {
    optics::Warnings warnings;
    const double index = optics::materialIndexRelativeToAir(
        *optics::portMaterialFromName(o->material), o->wavelength_nm, o->temperature_c, &warnings);
    printIndex(index, warnings);
  });
}

void addChromaticCommand(CLI::App& optics_app) {
  struct Options {
    std::string rig = "default", camera = "left", heat_map = "chromatic_aberration.png";
    double distance_m = 0.5;
    bool force = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = optics_app.add_subcommand(
      "chromatic",
      "lateral chromatic aberration: the red-blue pixel offset over the image for points at one "
      "distance, as statistics and a PNG heat map.\n\n"
      "Example:\n  hullmap optics chromatic --rig default --distance-m 0.5 --heat-map ca.png");
  command->add_option("--rig", o->rig, "rig file (JSON) or 'default'")->capture_default_str();
  command->add_option("--camera", o->camera, "which camera")
      ->check(CLI::IsMember({"left", "right"}))
      ->capture_default_str();
  command->add_option("--distance-m", o->distance_m, "camera-frame depth of the points, m")
      ->check(finiteIn(0.05, 100, "m"))
      ->capture_default_str();
  command->add_option("--heat-map", o->heat_map, "PNG to write")->capture_default_str();
  command->add_flag("--force", o->force, "replace --heat-map if it exists");
  command->callback([o] {
    if (!o->force) checkNewFile(o->heat_map);
    const StereoRig rig = loadRigAndWarn(o->rig).rig;
    const RefractiveCamera& camera = o->camera == "left" ? rig.left : rig.right;
    const ImageStatistics offset = redBlueOffset(camera, o->distance_m);
    if (!finiteEverywhere(offset)) {
      char distance[32];
      std::snprintf(distance, sizeof distance, "%g", o->distance_m);
      throw InputError(o->rig + ": " + o->camera + " camera: part of the image (centre, edges or corners) sees no " +
                       "point at z = " + distance + " m in red and blue (inside the port, or a lens whose " +
                       "distortion folds back inside the image?)");
    }
    char title[128];
    std::snprintf(title, sizeof title, "%s camera: red-blue offset, points at z = %.2f m",
                  o->camera.c_str(), o->distance_m);
    writeHeatMapPng(o->heat_map, offset.map, title, "px",
                    o->force ? ExistingFile::kReplace : ExistingFile::kKeep);
    std::printf("red-blue offset (px), %s camera, points at z = %.3f m\n", o->camera.c_str(), o->distance_m);
    std::printf("  centre %.4f  edge %.4f  corner %.4f  mean %.4f  max %.4f  (%d samples)\n",
                offset.centre, offset.edge, offset.corner, offset.mean, offset.max, offset.samples);
    std::printf("heat map: %s\n", o->heat_map.c_str());
  });
}

void addSensitivityCommand(CLI::App& optics_app) {
  struct Options {
    std::string rig = "default", assumed, truth, heat_maps, channel = "green";
    double distance_m = 0.5;
    bool force = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = optics_app.add_subcommand(
      "sensitivity",
      "what error a wrong assumption about the water makes: projection error (px) and stereo "
      "triangulation error (mm) over the image. --assumed and --true vary the rig's environment "
      "with key=value pairs (temperature_c, salinity_psu, depth_m, pressure_dbar, latitude_deg, "
      "air_temperature_c, air_pressure_pa, relative_humidity, co2_ppm, port_material, model, "
      "wavelength_nm, port_thickness_mm).\n\n"
      "Example:\n  hullmap optics sensitivity --rig default --assumed salinity_psu=0 "
      "--true salinity_psu=35 --distance-m 0.5");
  command->add_option("--rig", o->rig, "rig file (JSON, with an environment) or 'default'")
      ->capture_default_str();
  command->add_option("--assumed", o->assumed, "the conditions the model assumes")->required();
  command->add_option("--true", o->truth, "the conditions really met")->required();
  command->add_option("--distance-m", o->distance_m, "camera-frame depth of the points, m")
      ->check(finiteIn(0.05, 100, "m"))
      ->capture_default_str();
  command->add_option("--channel", o->channel, "colour channel")
      ->check(CLI::IsMember({"red", "green", "blue"}))
      ->capture_default_str();
  command->add_option("--heat-maps", o->heat_maps, "also write PNG heat maps into this folder")
      ->check(CLI::ExistingDirectory);
  command->add_flag("--force", o->force, "replace heat maps that exist");
  command->callback([o] {
    const std::string projection_map = o->heat_maps + "/sensitivity_projection_px.png";
    const std::string triangulation_map = o->heat_maps + "/sensitivity_triangulation_mm.png";
    if (!o->heat_maps.empty() && !o->force) {
      checkNewFile(projection_map);
      checkNewFile(triangulation_map);
    }
    const LoadedRig loaded = loadRigAndWarn(o->rig);
    if (!loaded.optics) {
      throw InputError(o->rig + ": gives media, not an environment, so there is nothing to vary");
    }
    optics::Warnings warnings;
    const OpticsVariation assumed = parseOpticsVariation(o->assumed, *loaded.optics, "--assumed");
    const OpticsVariation truth = parseOpticsVariation(o->truth, *loaded.optics, "--true");
    const StereoRig assumed_rig = applyVariation(loaded.rig, assumed, "--assumed", &warnings);
    const StereoRig true_rig = applyVariation(loaded.rig, truth, "--true", &warnings);
    printWarnings(warnings);
    const Channel channel = *channelFromName(o->channel);
    const Sensitivity result = analyseSensitivity(assumed_rig, true_rig, o->distance_m, channel);
    if (!o->heat_maps.empty()) {
      const ExistingFile existing = o->force ? ExistingFile::kReplace : ExistingFile::kKeep;
      writeHeatMapPng(projection_map, result.projection_px.map, "projection error, assumed vs true", "px", existing);
      writeHeatMapPng(triangulation_map, result.triangulation_mm.map, "triangulation error, assumed vs true", "mm",
                      existing);
    }
    std::printf("assumed: %s\ntrue:    %s\npoints at z = %.3f m, %s channel, left camera\n",
                o->assumed.c_str(), o->truth.c_str(), o->distance_m, channelName(channel));
    std::printf("  %-22s %9s %9s %9s %9s %9s\n", "", "centre", "edge", "corner", "mean", "max");
    auto cell = [](double value) -> std::string {
      if (std::isnan(value)) return "      n/a";
      char text[32];
      std::snprintf(text, sizeof text, "%9.4f", value);
      return text;
    };
    for (const auto& [name, s] : {std::pair<const char*, const ImageStatistics&>{"projection (px)", result.projection_px},
                                  {"triangulation (mm)", result.triangulation_mm}}) {
      std::printf("  %-22s %s %s %s %s %s\n", name, cell(s.centre).c_str(), cell(s.edge).c_str(),
                  cell(s.corner).c_str(), cell(s.mean).c_str(), cell(s.max).c_str());
    }
    const ImageStatistics& t = result.triangulation_mm;
    if (std::isnan(t.centre) || std::isnan(t.edge) || std::isnan(t.corner)) {
      std::printf("  (n/a: no stereo view there, the right camera does not see that point)\n");
    }
  });
}

void addWavelengthsCommand(CLI::App& optics_app) {
  struct Options {
    std::string response, illuminant, illuminant_column = "value", attenuation,
        attenuation_column = "value";
    double water_path_m = 0;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = optics_app.add_subcommand(
      "wavelengths",
      "dominant wavelength of each colour channel from the sensor's spectral response (CSV "
      "wavelength_nm,red,green,blue), weighted by an illuminant and by the light left after a "
      "water path (attenuation CSV in 1/m).\n\n"
      "Example:\n  hullmap optics wavelengths --response sensor.csv --attenuation water.csv "
      "--water-path-m 1.5");
  command->add_option("--response", o->response, "sensor response CSV")->required()->check(CLI::ExistingFile);
  command->add_option("--illuminant", o->illuminant, "illuminant CSV (wavelength_nm,<column>)")
      ->check(CLI::ExistingFile);
  command->add_option("--illuminant-column", o->illuminant_column, "its column")->capture_default_str();
  command->add_option("--attenuation", o->attenuation, "attenuation CSV, 1/m (wavelength_nm,<column>)")
      ->check(CLI::ExistingFile);
  command->add_option("--attenuation-column", o->attenuation_column, "its column")->capture_default_str();
  command->add_option("--water-path-m", o->water_path_m, "light's path through water, m")
      ->check(finiteIn(0, 1000, "m"))
      ->capture_default_str();
  command->callback([o] {
    const optics::SensorResponse response = optics::readSensorResponseCsv(o->response);
    std::optional<optics::Spectrum> illuminant, attenuation;
    if (!o->illuminant.empty()) illuminant = optics::readSpectrumCsv(o->illuminant, o->illuminant_column);
    if (!o->attenuation.empty()) attenuation = optics::readSpectrumCsv(o->attenuation, o->attenuation_column);
    PerChannel<double> wavelengths;
    try {
      wavelengths = optics::dominantWavelengths(response, illuminant ? &*illuminant : nullptr,
                                                attenuation ? &*attenuation : nullptr, o->water_path_m);
    } catch (const InputError& error) {
      throw InputError(o->response + ": " + error.what());
    }
    for (Channel channel : kAllChannels) std::printf("%s %.3f\n", channelName(channel), wavelengths[channel]);
  });
}

void addCtdCommand(CLI::App& optics_app) {
  struct Options {
    std::string rig = "default", log;
    std::vector<double> times_s;
  };
  auto o = std::make_shared<Options>();
  CLI::App* command = optics_app.add_subcommand(
      "ctd",
      "the water and its refractive indices at given times of a CTD log (CSV time_s, "
      "temperature_c, salinity_psu, depth_m or pressure_dbar), interpolated in time.\n\n"
      "Example:\n  hullmap optics ctd --rig default --log ctd.csv --time 12.5 --time 80");
  command->add_option("--rig", o->rig, "rig file with an environment, or 'default'")->capture_default_str();
  command->add_option("--log", o->log, "CTD log CSV")->required()->check(CLI::ExistingFile);
  command->add_option("--time", o->times_s, "times, s (the log's clock)")->required()->check(finiteNumber());
  command->callback([o] {
    const LoadedRig loaded = loadRigAndWarn(o->rig);
    if (!loaded.optics) throw InputError(o->rig + ": gives media, not an environment");
    const optics::CtdLog log = optics::CtdLog::read(o->log);
    std::string output = "time_s temperature_c salinity_psu pressure_dbar water_red water_green water_blue\n";
    optics::Warnings warnings;
    for (double time : o->times_s) {
      optics::Environment environment = loaded.optics->environment;
      environment.water = log.at(time, environment.water);
      const Media media = optics::mediaFromEnvironment(environment, loaded.optics->wavelengths_nm, &warnings);
      char line[256];
      std::snprintf(line, sizeof line, "%.3f %.4f %.4f %.3f %.9f %.9f %.9f\n", time,
                    environment.water.temperature_c, environment.water.salinity_psu,
                    environment.water.seaPressureDbar(), media[Channel::kRed].water,
                    media[Channel::kGreen].water, media[Channel::kBlue].water);
      output += line;
    }
    printWarnings(warnings);
    std::cout << output;
  });
}

}  // namespace

void addOpticsCommands(CLI::App& app) {
  CLI::App* optics_app = app.add_subcommand("optics", "refractive indices from the environment, and their effects");
  optics_app->require_subcommand(1);
  addWaterCommand(*optics_app);
  addAirCommand(*optics_app);
  addMaterialCommand(*optics_app);
  addChromaticCommand(*optics_app);
  addSensitivityCommand(*optics_app);
  addWavelengthsCommand(*optics_app);
  addCtdCommand(*optics_app);
}

}  // namespace hullmap::cli
