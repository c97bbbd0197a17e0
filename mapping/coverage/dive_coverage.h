// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "coverage/face_coverage.h"
#include "coverage/fouling_estimate.h"

namespace hullmap {

struct DiveCoverageOptions {
  std::string dive;
  std::string poses;   // TUM: world_from_camera of the left camera
  std::string mesh;    // PLY, world frame
  std::string hull;    // a hull file (coverage/hull_description.h) in the poses' world frame; empty: unknown
  std::string cloud;   // the fused cloud (PLY), for the fouling estimate; empty: none
  std::string output;  // the folder to write; must not exist
  CoverageThresholds thresholds;
  double cell_m = 0.01;  // of the unrolled map and its gaps
  FoulingEstimateOptions fouling;
};

// How well a dive saw the hull's mesh: which views see each face
// (geometry/face_visibility.h, every angle allowed), at what ground sample
// distance, angle, distance and time (coverage/face_coverage.h); the areas
// seen by one, two and three views or more and seen well; per region of
// the hull (coverage/surface_frame.h); where the hull is known, the area
// the images hold on it, mesh or no mesh (coverage/image_footprints.h);
// the gaps in the unrolled map (coverage/coverage_map.h); with a fused cloud, each region's suggested
// Level of Fouling (coverage/fouling_estimate.h). Writes the output folder whole or not at all:
// coverage.json (the returned JSON; README, "Coverage"), coverage_map.png,
// coverage_cells.png (the map's cells, one pixel each, row 0 at the map's
// lowest "down": 0 no surface, 85 unseen, 170 seen, 255 seen well),
// gsd_histogram.png and coverage_over_time.png. InputError where the mesh
// or the poses cannot be read, where no view sees any face of the mesh (a
// mesh and poses from different dives), or where the mesh lies far from
// the hull described.
nlohmann::json coverDive(const DiveCoverageOptions& options);

}  // namespace hullmap
