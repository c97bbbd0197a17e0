// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "backend/loop_detection.h"
#include "backend/pose_graph.h"

namespace hullmap {

// The back end's last step over a whole dive: loop closures between
// keyframes that see the same plates again (backend/loop_detection.h),
// then the pose graph of the odometry's chain and those closures
// (backend/pose_graph.h), so that the drift the loops reveal is spread
// over the path that made it.
//
// How much each edge is trusted, as measured against the simulator's
// truth (demo and first 600 survey frames): a step of the odometry's chain
// between keyframes (15 to 18 cm apart) is off by 0.1 to 0.4 mm and 0.01
// to 0.04 degrees; a loop closure across transects by 1.5 mm and 0.15
// degrees, the cameras' own lamps having moved with them between the two
// views (the shading of raised fouling moves, and its windows with it,
// the same way in every closure). Where tracking started a new segment the
// chain holds only a prediction: that edge is weak, and a loop closure
// can move the segment into place.
struct LoopClosureOptions {
  LoopDetectionOptions detection;
  double chain_sigma_m = 4e-4, chain_sigma_rad = 7e-4;
  double loop_sigma_m = 1.5e-3, loop_sigma_rad = 2.6e-3;
  double new_segment_sigma_m = 0.1, new_segment_sigma_rad = 0.1;
};

struct LoopClosureKeyframe {
  LoopKeyframe keyframe;
  int segment = 0;  // of the odometry
};

struct LoopClosureSummary {
  LoopDetectionSummary detection;
  int closures = 0;
  PoseGraphSummary pose_graph;
  double largest_correction_m = 0;  // how far the pose graph moved a keyframe, in the end
};

struct ClosedLoops {
  // The keyframes' poses after closing the loops (as many as the
  // keyframes, in their order); unchanged where no loop was found.
  std::vector<RigidTransform> world_from_camera;
  // The landmarks that tie the closures the pose graph kept, with their
  // sightings in the later keyframes.
  std::vector<LandmarkTrack> revisits;
  LoopClosureSummary summary;
};

// `images` gives a keyframe's images (by its index), read again; each is
// asked for a few times at most (the latest dozens are kept).
ClosedLoops closeLoops(const std::vector<LoopClosureKeyframe>& keyframes, const KeyframeImages& images,
                       const LoopClosureOptions& options);

}  // namespace hullmap
