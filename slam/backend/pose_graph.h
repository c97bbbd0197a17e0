// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "stereo/stereo_rig.h"

namespace hullmap {

// Pose-graph optimisation (Lu and Milios 1997; as ORB-SLAM's essential
// graph, Mur-Artal et al. 2015, but in SE(3): a stereo rig measures its
// scale): the keyframes' poses moved so that each measured relative pose
// between two of them holds as well as its uncertainty allows, in Ceres.
// The odometry's chain gives one edge per step, each loop closure one
// more; a loop closure's error then spreads over every step of the loop
// instead of sitting where it was found.
struct PoseGraphEdge {
  int from = 0, to = 0;            // keyframe indices
  RigidTransform from_T_to;        // the pose of `to` in `from`'s camera frame
  double sigma_m = 1e-3;           // standard deviation of each translation component
  double sigma_rad = 1e-3;         // of each rotation component (small angles)
  bool rejectable = false;         // a loop closure: dropped where it disagrees with the rest
};

struct PoseGraphSummary {
  int edges = 0;     // kept
  int rejected = 0;  // loop closures dropped
  std::vector<size_t> rejected_edges;  // which: indices into the edges
  double cost_before = 0, cost_after = 0;  // half the sum of squared whitened errors
  bool converged = false;
  double seconds = 0;
};

// Moves `world_from_camera` (one per keyframe) in place; `fixed` keyframe
// holds the frame (the gauge).
PoseGraphSummary optimisePoseGraph(std::vector<RigidTransform>& world_from_camera,
                                   const std::vector<PoseGraphEdge>& edges, int fixed = 0);

}  // namespace hullmap
