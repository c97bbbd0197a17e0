// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "coverage/coverage_map.h"

namespace hullmap {

// The unrolled hull in two panels, one above the other, each with its
// axes in metres, the 1 m region grid and a colour scale: the number of
// views (black: surface no view sees; grey: no surface), with the unseen
// gaps outlined and numbered; and the finest ground sample distance, with
// the gaps in what was seen well outlined and numbered. Written atomically;
// the path must not exist.
void writeCoverageMapPng(const std::string& path, const CoverageMap& map, const CoverageGaps& unseen,
                         const CoverageGaps& not_seen_well, const SurfaceFrame& frame,
                         const CoverageThresholds& thresholds);

// The seen area against the finest GSD of its faces, in bins of 0.05 mm,
// with the threshold marked.
void writeGsdHistogramPng(const std::string& path, const std::vector<FaceCoverage>& coverage,
                          const std::vector<double>& face_area_m2, const CoverageThresholds& thresholds);

// The area seen by one view or more, and seen well, against the dive's time.
struct CoverageOverTime {
  std::vector<double> time_s, area_seen_m2, area_seen_well_m2;
};
CoverageOverTime coverageOverTime(const std::vector<FaceCoverage>& coverage, const std::vector<double>& face_area_m2,
                                  const std::vector<double>& frame_time_s);
void writeCoverageOverTimePng(const std::string& path, const CoverageOverTime& series, double total_area_m2);

}  // namespace hullmap
