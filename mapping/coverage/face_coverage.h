// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "dataset/triangle_mesh.h"
#include "geometry/face_visibility.h"
#include "geometry/frame_views.h"

namespace hullmap {

// What "seen well" asks of a view: a ground sample distance fine enough to
// make out organisms a few millimetres long, at an angle square enough
// that the relief does not hide them.
struct CoverageThresholds {
  double gsd_m = 0.0005;
  double max_angle_rad = 60.0 * M_PI / 180.0;
};

// How the views of a dive saw one face of a mesh.
struct FaceCoverage {
  int views = 0;       // that see it whole, at any angle (geometry/face_visibility.h)
  int views_well = 0;  // of those, at most the thresholds' GSD and angle
  // The finest ground sample distance of any view: the side of the square
  // one pixel covers on the face, sqrt(face area / its area in the image),
  // the image area from the corners' exact refractive projections.
  float best_gsd_m = std::numeric_limits<float>::infinity();
  // The squarest view: the angle between the face's normal and the water
  // ray that sees its centroid (not the line to the camera's centre, which
  // a flat port bends away from).
  float best_angle_rad = std::numeric_limits<float>::infinity();
  float distance_m = std::numeric_limits<float>::quiet_NaN();  // camera centre to centroid, finest view
  double first_seen_s = std::numeric_limits<double>::quiet_NaN();       // the earliest view's time
  double first_seen_well_s = std::numeric_limits<double>::quiet_NaN();  // the earliest good view's
};

// Each face's coverage from the views that see it (`visible`, from
// visibleViews with any angle allowed); `view_time_s[v]` is view v's
// frame time. On every core.
std::vector<FaceCoverage> faceCoverage(const TriangleMesh& mesh, const std::vector<FrameView>& views,
                                       const std::vector<double>& view_time_s,
                                       const std::vector<std::vector<FaceView>>& visible,
                                       const CoverageThresholds& thresholds);

}  // namespace hullmap
