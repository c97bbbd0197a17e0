// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "dataset/trajectory.h"
#include "rig/rig_file.h"
#include "simulator/hull_form.h"
#include "simulator/hull_structure.h"
#include "simulator/renderer.h"
#include "simulator/simulate.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// Everything a simulated hull dive is made of, before any pixel is traced:
// the hull, its steelwork, the water, the render settings and the left
// camera's poses (at each frame's timestamp, and when its shutter closes).
struct HullDivePlan {
  HullForm hull;
  HullStructure structure;
  WaterOptics water;
  RenderSettings render;
  std::vector<StampedPose> poses, poses_at_shutter_close;
  int mesh_stride_cells = 1;  // the ground-truth mesh samples the atlas every this many cells
};

// Where both cameras of a rig are while frame `frame`'s shutter is open.
struct StereoExposure {
  Exposure left, right;
};
StereoExposure stereoExposure(const HullDivePlan& plan, size_t frame, const StereoRig& rig);

// The presets that survey a hull: tiny (three frames at 1 sample per pixel,
// for tests), demo (a 1.5 m x 1.2 m patch round a sea chest, crossed by a
// butt and a seam weld) and survey (20 m of side and bilge with its bilge
// keel, thousands of frames, for scale; its mesh is sampled every 4 mm,
// since meshing 90 m^2 at 0.5 mm would take gigabytes).
std::vector<std::string> hullDivePresets();

// The plan of a hull preset for a rig whose channels see the optics'
// wavelengths, with the options' seed, stand-off, frame limit, exposure and
// water applied. InputError for an unknown preset or impossible options.
HullDivePlan planHullDive(const SimulationOptions& options, const StereoRig& rig, const RigOptics& optics);

}  // namespace hullmap
