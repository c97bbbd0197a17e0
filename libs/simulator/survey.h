// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "dataset/trajectory.h"
#include "simulator/hull_form.h"

namespace hullmap {

// A lawn-mower survey of a patch of hull: transects along the ship (x) at a
// stand-off from the surface, stepped down the section (s) so that
// neighbouring transects overlap, driven at constant speed and alternating
// direction, with the vehicle wobbling smoothly in pitch, roll and yaw and,
// where `standoff_wander_m` is not 0, drifting smoothly towards and away
// from the hull, as a vehicle without a distance controller does.
struct SurveyPlan {
  double x_start_m = 10, x_end_m = 12;  // along the hull
  double s_start_m = 1, s_end_m = 2;    // down the section from the waterline
  double standoff_m = 0.6;              // camera centre to hull surface
  double standoff_wander_m = 0;         // amplitude of the stand-off's drift about standoff_m
  double speed_m_s = 0.3;
  double frame_rate_hz = 5;
  double transect_spacing_m = 0.4;      // see transectSpacing
  double wobble_deg = 2;                // amplitude of each wobble angle
  unsigned seed = 1;

  std::string problem() const;
};

// The spacing of transects for a given overlap (0 to 1) of the footprint
// across them, a camera with field of view `field_of_view_rad` across the
// transect (in water) at stand-off `standoff_m` from a flat surface.
double transectSpacing(double field_of_view_rad, double standoff_m, double overlap);

// The left camera's world_from_camera pose at every frame; the camera looks
// along the inward surface normal, image right pointing back along the ship
// and image down down the section. With a time offset, where the camera is
// that long after each frame's timestamp (the shutter closing, for motion
// blur); the timestamps stay the frames'. Throws InputError for an
// impossible plan.
std::vector<StampedPose> lawnMowerSurvey(const HullForm& hull, const SurveyPlan& plan, double time_offset_s = 0);

}  // namespace hullmap
