// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "image_statistics.h"
#include "stereo/stereo_rig.h"

namespace hullmap::cli {

struct CameraReportOptions {
  std::string rig = "default";
  std::string channel = "green";
  double fit_distance_m = 1.0;
  std::string json_path;     // empty: text only
  std::string heat_map_dir;  // empty: no PNG heat maps
  bool force = false;        // replace the JSON and heat maps where they exist
};

// Angles between the rays through opposite image edges, radians; NaN where
// an edge sees no water (aperture, total internal reflection).
struct FieldOfView {
  double horizontal = 0, vertical = 0, diagonal = 0;
};

// Pixel distance between where the exact model sees a point at one
// camera-frame depth and where a pinhole puts it, over the image.
struct DistanceShifts {
  double distance_m = 0;
  ImageStatistics in_air_pinhole;  // the lens alone, as if the port were not there
  ImageStatistics fitted_pinhole;  // a pinhole with distortion fitted in water
};

struct CameraReport {
  std::string camera;
  FieldOfView in_air, in_water;
  std::vector<DistanceShifts> shifts;
};

std::vector<CameraReport> buildCameraReports(const StereoRig& rig, Channel channel,
                                             double fit_distance_m);
void runCameraReport(const CameraReportOptions& options);

}  // namespace hullmap::cli
