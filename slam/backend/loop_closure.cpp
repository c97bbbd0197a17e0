// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/loop_closure.h"

#include <algorithm>
#include <deque>
#include <map>

namespace hullmap {
namespace {

constexpr size_t kKeptImages = 32;  // 50 MB at 1024 x 768

PoseGraphEdge measuredEdge(int from, int to, const RigidTransform& from_T_to, double sigma_m, double sigma_rad) {
  PoseGraphEdge edge;
  edge.from = from;
  edge.to = to;
  edge.from_T_to = from_T_to;
  edge.sigma_m = sigma_m;
  edge.sigma_rad = sigma_rad;
  return edge;
}

}  // namespace

ClosedLoops closeLoops(const std::vector<LoopClosureKeyframe>& keyframes, const KeyframeImages& images,
                       const LoopClosureOptions& options) {
  ClosedLoops result;
  LoopClosureSummary& report = result.summary;
  // A keyframe's candidates are mostly the last one's: the images of the
  // latest few dozen asked for are kept.
  std::map<int, std::array<cv::Mat1f, 2>> kept;
  std::deque<int> asked;
  const KeyframeImages cached = [&](int keyframe) {
    auto found = kept.find(keyframe);
    if (found != kept.end()) return found->second;
    if (asked.size() >= kKeptImages) {
      kept.erase(asked.front());
      asked.pop_front();
    }
    asked.push_back(keyframe);
    return kept[keyframe] = images(keyframe);
  };
  std::vector<LoopKeyframe> placed;
  for (const LoopClosureKeyframe& keyframe : keyframes) placed.push_back(keyframe.keyframe);
  // The odometry's chain: its steps are the measurements, whatever the
  // pose graph makes of the poses.
  std::vector<PoseGraphEdge> chain;
  for (size_t k = 1; k < keyframes.size(); ++k) {
    const RigidTransform step = placed[k - 1].world_from_camera.inverse() * placed[k].world_from_camera;
    PoseGraphEdge edge = measuredEdge(static_cast<int>(k - 1), static_cast<int>(k), step, options.chain_sigma_m,
                                      options.chain_sigma_rad);
    if (keyframes[k].segment != keyframes[k - 1].segment) {
      edge.sigma_m = options.new_segment_sigma_m;
      edge.sigma_rad = options.new_segment_sigma_rad;
    }
    chain.push_back(edge);
  }
  std::vector<PoseGraphEdge> loops;
  std::vector<std::vector<LandmarkTrack>> tracks_of_loop;
  std::vector<size_t> rejected_loops;  // by the latest solve, indices into `loops`
  for (int later = 0; later < static_cast<int>(placed.size()); ++later) {
    const std::vector<LoopClosure> closures = loopsOf(placed, later, cached, options.detection, report.detection);
    if (closures.empty()) continue;
    for (const LoopClosure& closure : closures) {
      PoseGraphEdge edge = measuredEdge(closure.earlier, closure.later, closure.earlier_from_later,
                                        options.loop_sigma_m, options.loop_sigma_rad);
      edge.rejectable = true;
      loops.push_back(edge);
      tracks_of_loop.push_back(closure.tracks);
    }
    report.closures += static_cast<int>(closures.size());
    // The graph up to this keyframe; the ones after it, not yet tied to
    // anything but their chain, move with it.
    std::vector<RigidTransform> poses;
    for (int k = 0; k <= later; ++k) poses.push_back(placed[static_cast<size_t>(k)].world_from_camera);
    std::vector<PoseGraphEdge> edges(chain.begin(), chain.begin() + later);
    edges.insert(edges.end(), loops.begin(), loops.end());
    const PoseGraphSummary run = optimisePoseGraph(poses, edges, 0);
    report.pose_graph.edges = run.edges;
    report.pose_graph.rejected = run.rejected;  // of every closure so far, as the last solve judged them
    report.pose_graph.seconds += run.seconds;
    report.pose_graph.converged = run.converged;
    rejected_loops.clear();
    for (const size_t e : run.rejected_edges) rejected_loops.push_back(e - static_cast<size_t>(later));
    const RigidTransform correction = poses.back() * placed[static_cast<size_t>(later)].world_from_camera.inverse();
    for (size_t k = 0; k < placed.size(); ++k) {
      RigidTransform moved = k <= static_cast<size_t>(later) ? poses[k] : correction * placed[k].world_from_camera;
      moved.rotation.normalize();  // many corrections in a row would let its norm drift
      placed[k].world_from_camera = moved;
    }
  }
  // How far the closures moved a keyframe in the end (a correction on the
  // way swings the keyframes after it about the latest, further than the
  // later closures leave them).
  for (size_t k = 0; k < placed.size(); ++k) {
    result.world_from_camera.push_back(placed[k].world_from_camera);
    report.largest_correction_m =
        std::max(report.largest_correction_m,
                 (placed[k].world_from_camera.translation - keyframes[k].keyframe.world_from_camera.translation).norm());
  }
  for (size_t loop = 0; loop < loops.size(); ++loop) {
    if (std::find(rejected_loops.begin(), rejected_loops.end(), loop) != rejected_loops.end()) continue;
    result.revisits.insert(result.revisits.end(), tracks_of_loop[loop].begin(), tracks_of_loop[loop].end());
  }
  return result;
}

}  // namespace hullmap
