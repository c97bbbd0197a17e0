// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "dataset/triangle_mesh.h"
#include "geometry/frame_views.h"

namespace hullmap {

// What a simulated dive truly saw of its hull, independent of any mesh
// and of the ray caster that the coverage report uses: points drawn over
// the ground-truth surface (ground_truth/hull_mesh.ply), each face with
// the chance of its share of `face_area_m2` (the moulded hull's area
// beneath it, surface_frame.h, as the report counts area), reproducibly;
// and, for each, the views whose true depth map
// (DIR/left_FRAME.tiff, DIR/right_FRAME.tiff) shows it: it projects into
// the image through the exact model, and one of the four pixels round
// its projection holds its depth to within max(2 mm, 0.5 %). An estimate
// of area, with its standard error from the sampling.
struct TrueCoverage {
  long samples = 0;
  double area_m2 = 0;  // of the ground-truth surface: the sum of face_area_m2
  double area_seen_m2 = 0, area_seen_2_views_m2 = 0;
  double area_seen_standard_error_m2 = 0;
  std::vector<Eigen::Vector3f> points;  // the samples, world frame
  std::vector<int> views_of_point;      // how many views see each
};
TrueCoverage trueCoverage(const TriangleMesh& truth, const std::vector<double>& face_area_m2,
                          const std::vector<FrameView>& views,
                          const std::string& depth_folder, long samples = 200000);

}  // namespace hullmap
