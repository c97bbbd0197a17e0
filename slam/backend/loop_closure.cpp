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

std::vector<RigidTransform> closeLoops(const std::vector<LoopClosureKeyframe>& keyframes, const KeyframeImages& images,
                                       const LoopClosureOptions& options, LoopClosureSummary* summary) {
  LoopClosureSummary report;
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
  for (int later = 0; later < static_cast<int>(placed.size()); ++later) {
    const std::vector<LoopClosure> closures = loopsOf(placed, later, cached, options.detection, report.detection);
    if (closures.empty()) continue;
    for (const LoopClosure& closure : closures) {
      PoseGraphEdge edge = measuredEdge(closure.earlier, closure.later, closure.earlier_from_later,
                                        options.loop_sigma_m, options.loop_sigma_rad);
      edge.rejectable = true;
      loops.push_back(edge);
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
    const RigidTransform correction = poses.back() * placed[static_cast<size_t>(later)].world_from_camera.inverse();
    for (size_t k = 0; k < placed.size(); ++k) {
      RigidTransform moved = k <= static_cast<size_t>(later) ? poses[k] : correction * placed[k].world_from_camera;
      moved.rotation.normalize();  // many corrections in a row would let its norm drift
      report.largest_correction_m = std::max(report.largest_correction_m,
                                             (moved.translation - keyframes[k].keyframe.world_from_camera.translation).norm());
      placed[k].world_from_camera = moved;
    }
  }
  std::vector<RigidTransform> poses;
  for (const LoopKeyframe& keyframe : placed) poses.push_back(keyframe.world_from_camera);
  if (summary) *summary = report;
  return poses;
}

}  // namespace hullmap
