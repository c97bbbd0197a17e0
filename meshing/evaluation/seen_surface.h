// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "camera/refractive_camera.h"
#include "dataset/triangle_mesh.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// The faces of a ground-truth mesh that at least `min_frames` frames' true
// depth maps see (DIR/left_FRAME.tiff, frame k taken from
// `world_from_camera[k]` by `camera`): every pixel's true surface point is
// placed in the world and the cubes of side `voxel_m` it falls in are
// counted once per frame; a face is seen where the cube of its centroid
// was counted often enough. What Tanks and Temples calls the evaluation
// region: a mesh of the whole simulated hull holds much that no left
// camera saw, which no reconstruction from left depth maps can recall.
std::vector<bool> facesSeenByFrames(const TriangleMesh& mesh, const std::string& depth_folder,
                                    const std::vector<RigidTransform>& world_from_camera,
                                    const RefractiveCamera& camera, int min_frames, double voxel_m = 0.002);

}  // namespace hullmap
