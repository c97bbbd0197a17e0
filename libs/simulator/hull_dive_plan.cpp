// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/hull_dive_plan.h"

#include <cmath>

#include "core/error.h"
#include "simulator/jerlov_water.h"
#include "simulator/procedural_noise.h"
#include "simulator/survey.h"

namespace hullmap {
namespace {

constexpr double kTransectOverlap = 0.6;  // of the vertical footprint

}  // namespace

StereoExposure stereoExposure(const HullDivePlan& plan, size_t frame, const StereoRig& rig) {
  const RigidTransform left_from_right = rig.right_from_left.inverse();
  const Exposure left{plan.poses[frame].world_from_camera, plan.poses_at_shutter_close[frame].world_from_camera};
  return {left, Exposure{left.open * left_from_right, left.close * left_from_right}};
}

std::vector<std::string> hullDivePresets() { return {"tiny", "demo", "survey"}; }

HullDivePlan planHullDive(const SimulationOptions& options, const StereoRig& rig, const RigOptics& optics) {
  HullDivePlan plan;
  plan.hull = HullForm{30, 6, 5, 1.5};
  plan.water = jerlovWater(options.water_type, optics.wavelengths_nm);
  // Marine snow at an assumed one particle per litre: in-situ counts of
  // aggregates above 0.5 mm span orders of magnitude round that in coastal
  // surface waters (Alldredge & Silver 1988 review them).
  plan.water.marine_snow = MarineSnow{1000, mix64(options.seed ^ 0x6d61726e65ULL)};
  SurveyPlan survey;
  survey.s_start_m = 2.0;  // down the side, towards the bilge
  if (options.preset == "tiny") {
    survey.x_start_m = 10;
    survey.x_end_m = 10.12;  // three frames
    survey.s_end_m = 2.0;
    plan.render.samples_per_axis = 1;
  } else if (options.preset == "demo") {
    survey.x_start_m = 10;
    survey.x_end_m = 11.5;
    survey.s_end_m = 3.2;
    plan.structure.sea_chest = SeaChest{};
  } else if (options.preset == "survey") {
    survey.x_start_m = 5;
    survey.x_end_m = 25;
    survey.s_start_m = 1.0;
    survey.s_end_m = 4.6;
    plan.structure.sea_chest = SeaChest{};
    plan.structure.bilge_keel = BilgeKeel{};
    plan.mesh_stride_cells = 8;
  } else {
    throw InputError("unknown preset '" + options.preset + "' (tiny, demo, survey, calibration)");
  }
  if (options.frames && *options.frames < 1) throw InputError("--frames must be at least 1");
  if (options.standoff_m) {
    if (!(*options.standoff_m >= 0.1 && *options.standoff_m <= 3)) throw InputError("--standoff-m must lie in 0.1 to 3 m");
    survey.standoff_m = *options.standoff_m;
  }
  if (!(options.standoff_wander_m >= 0 && options.standoff_wander_m <= 0.5 * survey.standoff_m)) {
    throw InputError("--standoff-wander-m must lie in 0 to half the stand-off");
  }
  survey.standoff_wander_m = options.standoff_wander_m;
  if (!(options.exposure_s >= 0 && options.exposure_s <= 0.1)) throw InputError("the exposure must lie in 0 to 100 ms");

  // Transects overlap by a fixed fraction of the vertical footprint.
  const Eigen::Vector2d centre(rig.left.lens().intrinsics().cx, rig.left.lens().intrinsics().cy);
  const auto top = rig.left.backproject({centre.x(), -0.5}, Channel::kGreen);
  const auto bottom = rig.left.backproject({centre.x(), rig.left.imageSize().height - 0.5}, Channel::kGreen);
  if (!top || !bottom) throw RuntimeFailure("the rig sees no water at its top or bottom edge");
  const double vertical_fov = std::acos(top->direction.dot(bottom->direction));
  survey.transect_spacing_m = transectSpacing(vertical_fov, survey.standoff_m, kTransectOverlap);
  survey.seed = static_cast<unsigned>(options.seed);
  plan.poses = lawnMowerSurvey(plan.hull, survey);
  plan.poses_at_shutter_close = lawnMowerSurvey(plan.hull, survey, options.exposure_s);
  if (options.frames && static_cast<size_t>(*options.frames) < plan.poses.size()) {
    plan.poses.resize(*options.frames);
    plan.poses_at_shutter_close.resize(*options.frames);
  }
  return plan;
}

}  // namespace hullmap
