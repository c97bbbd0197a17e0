// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "atlas/texture_atlas.h"
#include "levelling/local_seam_levelling.h"
#include "levelling/seam_levelling.h"
#include "radiometry/lighting_fit.h"
#include "selection/view_selection.h"

namespace hullmap {

struct DiveTexturingOptions {
  std::string dive;
  std::string poses;   // TUM: world_from_camera of the left camera
  std::string mesh;    // PLY, world frame
  std::string output;  // .glb, must not exist
  std::string exclude_frames;  // frames not to texture from (dataset/frame_list.h), kept apart for `eval texture`; empty: none
  PottsSelectionOptions selection;
  TextureAtlasOptions atlas;
  bool compensate_lighting = false;  // fit the lighting model and texture with it removed (radiometry/)
  bool level_seams = true;  // levelling/seam_levelling.h
  SeamLevellingOptions levelling;
  bool level_seams_locally = true;  // then levelling/local_seam_levelling.h
  LocalSeamLevellingOptions local_levelling;
};

struct DiveTexturingSummary {
  std::vector<size_t> excluded_frames;
  size_t views = 0, faces = 0, faces_textured = 0, face_views = 0;  // face_views: (face, view) pairs seen
  PottsSolution selection;  // its labels aside
  size_t charts = 0;
  std::vector<std::pair<int, int>> pages;  // width, height
  long texels = 0;
  LightingFit lighting;
  SeamLevellingSummary levelling;
  LocalSeamLevellingSummary local_levelling;
  double seconds_visibility = 0, seconds_lighting = 0, seconds_selection = 0, seconds_atlas = 0, seconds_levelling = 0, seconds_local_levelling = 0, seconds_writing = 0, seconds = 0;
};

// Textures the mesh from the dive's images (both cameras of every frame)
// and writes it as a glTF binary (gltf/glb_export.h): each face seen whole
// by some view (geometry/face_visibility.h) takes the view in which it is
// largest, with a Potts term against seams (selection/view_selection.h),
// among the views whose colour of it agrees with the others' (the
// lighting model fitted to the faces' brightness in their views,
// radiometry/lighting_fit.h, tells); with compensate_lighting that
// lighting is divided out;
// the atlas samples each channel through its own exact projection
// (atlas/texture_atlas.h); seams are levelled globally, then locally
// (levelling/). InputError
// naming the file before any work: a dive `dive check` refuses, a frame
// without a pose, a mesh without faces, an output that exists or cannot
// be written. Shows progress.
DiveTexturingSummary textureDive(const DiveTexturingOptions& options);

}  // namespace hullmap
