// SPDX-License-Identifier: GPL-3.0-or-later
#include "camera_report.h"
#include "commands.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "camera/perspective_approximation.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_check.h"
#include "rig/rig_file.h"

namespace hullmap::cli {
namespace {

constexpr double kReportDistancesM[] = {0.3, 0.5, 1.0, 3.0};
constexpr double kDegrees = 180.0 / M_PI;

double angleBetween(const std::optional<Eigen::Vector3d>& a, const std::optional<Eigen::Vector3d>& b) {
  if (!a || !b) return NAN;
  return std::atan2(a->cross(*b).norm(), a->dot(*b));
}

FieldOfView fieldOfView(const ImageSize& size, const Eigen::Vector2d& centre,
                        const std::function<std::optional<Eigen::Vector3d>(Eigen::Vector2d)>& ray) {
  const double right = size.width - 0.5, bottom = size.height - 0.5;
  FieldOfView fov;
  fov.horizontal = angleBetween(ray({-0.5, centre.y()}), ray({right, centre.y()}));
  fov.vertical = angleBetween(ray({centre.x(), -0.5}), ray({centre.x(), bottom}));
  fov.diagonal = angleBetween(ray({-0.5, -0.5}), ray({right, bottom}));
  return fov;
}

// How far `project` puts points at camera-frame depth z from where the
// exact model sees them, over the image.
template <typename Project>
ImageStatistics shiftsAt(const RefractiveCamera& camera, Channel channel, double distance_m,
                         Project project) {
  const Eigen::Vector2d centre(camera.lens().intrinsics().cx, camera.lens().intrinsics().cy);
  return statisticsOverImage(camera.imageSize(), centre,
                             [&](const Eigen::Vector2d& pixel) -> std::optional<double> {
                               const std::optional<Ray> ray = camera.backproject(pixel, channel);
                               if (!ray) return std::nullopt;
                               const std::optional<Eigen::Vector3d> point = ray->pointAtZ(distance_m);
                               if (!point) return std::nullopt;
                               const std::optional<Eigen::Vector2d> approximate = project(*point);
                               if (!approximate) return std::nullopt;
                               return (*approximate - pixel).norm();
                             });
}

CameraReport reportCamera(const std::string& name, const RefractiveCamera& camera, Channel channel,
                          double fit_distance_m) {
  CameraReport report;
  report.camera = name;
  const Eigen::Vector2d centre(camera.lens().intrinsics().cx, camera.lens().intrinsics().cy);
  report.in_air = fieldOfView(camera.imageSize(), centre, [&](const Eigen::Vector2d& pixel) {
    return camera.lens().backprojectToDirection(pixel);
  });
  report.in_water = fieldOfView(camera.imageSize(), centre,
                                [&](const Eigen::Vector2d& pixel) -> std::optional<Eigen::Vector3d> {
                                  const std::optional<Ray> ray = camera.backproject(pixel, channel);
                                  if (!ray) return std::nullopt;
                                  return ray->direction;
                                });
  const PerspectiveApproximation fitted = PerspectiveApproximation::fit(camera, fit_distance_m);
  for (double distance : kReportDistancesM) {
    DistanceShifts shifts;
    shifts.distance_m = distance;
    // Both pinholes are evaluated without image bounds: a point the pinhole
    // puts outside the image still has a shift.
    shifts.in_air_pinhole = shiftsAt(camera, channel, distance, [&](const Eigen::Vector3d& point) {
      return camera.lens().projectDirection(point);
    });
    shifts.fitted_pinhole = shiftsAt(camera, channel, distance, [&](const Eigen::Vector3d& point) {
      return fitted.lens(channel).projectDirection(point);
    });
    report.shifts.push_back(shifts);
  }
  return report;
}

std::string degrees(double radians) {
  if (std::isnan(radians)) return "   n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%6.1f", radians * kDegrees);
  return text;
}

nlohmann::json toJson(const FieldOfView& fov) {
  auto value = [](double radians) -> nlohmann::json {
    if (std::isnan(radians)) return nullptr;
    return radians * kDegrees;
  };
  return {{"horizontal_deg", value(fov.horizontal)},
          {"vertical_deg", value(fov.vertical)},
          {"diagonal_deg", value(fov.diagonal)}};
}

void printReport(const StereoRig& rig, const std::vector<CameraReport>& reports, Channel channel,
                 double fit_distance_m, const std::string& rig_name) {
  std::printf("hullmap camera report: rig %s, %s channel\n", rig_name.c_str(), channelName(channel));
  std::printf("baseline %.2f mm\n", rig.baselineM() * 1000);
  for (const CameraReport& report : reports) {
    const RefractiveCamera& camera = report.camera == "left" ? rig.left : rig.right;
    const Intrinsics& k = camera.lens().intrinsics();
    const FlatPort& port = camera.port();
    const RefractiveIndices& n = camera.media()[channel];
    std::printf("\n%s camera: %d x %d px, fx %.2f fy %.2f cx %.2f cy %.2f, distortion %s\n",
                report.camera.c_str(), camera.imageSize().width, camera.imageSize().height, k.fx,
                k.fy, k.cx, k.cy, distortionModelName(camera.lens().distortion().model).c_str());
    std::printf("  port: distance %.1f mm, thickness %.1f mm, diameter %.0f mm, tilt %.2f deg\n",
                port.distance_m * 1000, port.thickness_m * 1000, port.diameter_m * 1000,
                std::acos(std::clamp(port.normal.z(), -1.0, 1.0)) * kDegrees);
    std::printf("  indices: air %.5f, port %.5f, water %.5f\n", n.air, n.port, n.water);
    std::printf("  field of view (deg)   horizontal  vertical  diagonal\n");
    std::printf("    in air                  %s    %s    %s\n", degrees(report.in_air.horizontal).c_str(),
                degrees(report.in_air.vertical).c_str(), degrees(report.in_air.diagonal).c_str());
    std::printf("    in water                %s    %s    %s\n", degrees(report.in_water.horizontal).c_str(),
                degrees(report.in_water.vertical).c_str(), degrees(report.in_water.diagonal).c_str());
    std::printf("  pixel shift of a pinhole against the refractive model (px), points at depth z:\n");
    std::printf("    %-8s | %-40s | %s\n", "", "in-air pinhole (port ignored)",
                ("pinhole with distortion fitted in water at " + std::to_string(fit_distance_m).substr(0, 4) + " m").c_str());
    std::printf("    %-8s | %7s %7s %7s %7s %7s | %7s %7s %7s %7s %7s\n", "z (m)", "centre", "edge",
                "corner", "mean", "max", "centre", "edge", "corner", "mean", "max");
    for (const DistanceShifts& s : report.shifts) {
      const ImageStatistics& a = s.in_air_pinhole;
      const ImageStatistics& f = s.fitted_pinhole;
      std::printf("    %-8.2f | %7.2f %7.2f %7.2f %7.2f %7.2f | %7.3f %7.3f %7.3f %7.3f %7.3f\n",
                  s.distance_m, a.centre, a.edge, a.corner, a.mean, a.max, f.centre, f.edge,
                  f.corner, f.mean, f.max);
    }
  }
}

constexpr const char* kCameras[] = {"left", "right"};

// "DIR/left_pixel_shift_fitted_pinhole_0.30m.png"; `pinhole` is
// fitted_pinhole or in_air_pinhole.
std::string heatMapPath(const std::string& folder, const std::string& camera, const char* pinhole,
                        double distance_m) {
  char distance[32];
  std::snprintf(distance, sizeof distance, "%.2fm", distance_m);
  return folder + "/" + camera + "_pixel_shift_" + pinhole + "_" + distance + ".png";
}

// Every file the report will write, checked before any work: none exists
// (unless --force) and each can be written.
void checkOutputs(const CameraReportOptions& options) {
  std::vector<std::string> paths;
  if (!options.json_path.empty()) paths.push_back(options.json_path);
  if (!options.heat_map_dir.empty()) {
    for (const char* camera : kCameras) {
      for (double distance : kReportDistancesM) {
        for (const char* pinhole : {"fitted_pinhole", "in_air_pinhole"}) {
          paths.push_back(heatMapPath(options.heat_map_dir, camera, pinhole, distance));
        }
      }
    }
  }
  for (const std::string& path : paths) {
    if (options.force && std::filesystem::exists(path)) continue;
    try {
      checkNewFile(path);
    } catch (const InputError& error) {
      throw InputError(std::string(error.what()) + (options.force ? "" : " (use --force to replace it)"));
    }
  }
}

// Every statistic a finite number: where no pixel of a part of the image
// sees a point at a distance (a lens whose distortion folds back inside
// the image, say) there is no shift to report, and NaN printed as a
// result reads as one.
void checkFinite(const std::vector<CameraReport>& reports, const std::string& rig_name) {
  for (const CameraReport& report : reports) {
    for (const DistanceShifts& s : report.shifts) {
      for (const ImageStatistics* statistics : {&s.in_air_pinhole, &s.fitted_pinhole}) {
        if (!finiteEverywhere(*statistics)) {
          char distance[32];
          std::snprintf(distance, sizeof distance, "%.2f", s.distance_m);
          throw InputError(rig_name + ": " + report.camera + " camera: part of the image (centre, edges or corners) sees no point at z = " +
                           distance + " m (does its lens' distortion fold back inside the image?)");
        }
      }
    }
  }
}

void writeHeatMaps(const std::vector<CameraReport>& reports, const CameraReportOptions& options) {
  const ExistingFile existing = options.force ? ExistingFile::kReplace : ExistingFile::kKeep;
  for (const CameraReport& report : reports) {
    for (const DistanceShifts& s : report.shifts) {
      char distance[32];
      std::snprintf(distance, sizeof distance, "%.2fm", s.distance_m);
      writeHeatMapPng(heatMapPath(options.heat_map_dir, report.camera, "fitted_pinhole", s.distance_m),
                      s.fitted_pinhole.map,
                      report.camera + ", z " + distance + ": pinhole fitted at " +
                          std::to_string(options.fit_distance_m).substr(0, 4) + " m vs refractive",
                      "px", existing);
      writeHeatMapPng(heatMapPath(options.heat_map_dir, report.camera, "in_air_pinhole", s.distance_m),
                      s.in_air_pinhole.map, report.camera + ", z " + distance + ": in-air pinhole vs refractive",
                      "px", existing);
    }
  }
}

}  // namespace

std::vector<CameraReport> buildCameraReports(const StereoRig& rig, Channel channel,
                                             double fit_distance_m) {
  return {reportCamera(kCameras[0], rig.left, channel, fit_distance_m),
          reportCamera(kCameras[1], rig.right, channel, fit_distance_m)};
}

void runCameraReport(const CameraReportOptions& options) {
  checkOutputs(options);
  const StereoRig rig = loadRigAndWarn(options.rig).rig;
  const Channel channel = *channelFromName(options.channel);
  const std::vector<CameraReport> reports = buildCameraReports(rig, channel, options.fit_distance_m);
  checkFinite(reports, options.rig);
  if (!options.json_path.empty()) {
    nlohmann::json document{{"format", "hullmap-camera-report/1"},
                            {"rig", options.rig},
                            {"channel", channelName(channel)},
                            {"baseline_m", rig.baselineM()},
                            {"fit_distance_m", options.fit_distance_m},
                            {"cameras", nlohmann::json::array()}};
    for (const CameraReport& report : reports) {
      nlohmann::json camera{{"camera", report.camera},
                            {"field_of_view_in_air", toJson(report.in_air)},
                            {"field_of_view_in_water", toJson(report.in_water)},
                            {"pixel_shift", nlohmann::json::array()}};
      for (const DistanceShifts& s : report.shifts) {
        camera["pixel_shift"].push_back({{"distance_m", s.distance_m},
                                         {"in_air_pinhole", toJson(s.in_air_pinhole, "px")},
                                         {"fitted_pinhole", toJson(s.fitted_pinhole, "px")}});
      }
      document["cameras"].push_back(camera);
    }
    writeFileAtomically(options.json_path, document.dump(2) + "\n",
                        options.force ? ExistingFile::kReplace : ExistingFile::kKeep);
  }
  if (!options.heat_map_dir.empty()) writeHeatMaps(reports, options);
  printReport(rig, reports, channel, options.fit_distance_m, options.rig);
}

}  // namespace hullmap::cli
