// SPDX-License-Identifier: GPL-3.0-or-later
#include "selection/view_selection.h"

#include <algorithm>
#include <limits>

namespace hullmap {

static_assert(kNoView == PottsProblem::kNoLabel, "a face no view sees is a node without a label");

PottsSolution pottsViewPerFace(const TriangleMesh& mesh, const std::vector<std::vector<FaceView>>& visible,
                               const PottsSelectionOptions& options) {
  PottsProblem problem;
  problem.smoothness = options.smoothness;
  problem.candidates.resize(visible.size());
  for (size_t f = 0; f < visible.size(); ++f) {
    float largest = 0;
    for (const FaceView& candidate : visible[f]) largest = std::max(largest, candidate.projected_area_px2);
    if (!(largest > 0)) continue;
    for (const FaceView& candidate : visible[f]) {
      problem.candidates[f].push_back({static_cast<int>(candidate.view), 1.0 - candidate.projected_area_px2 / largest});
    }
  }
  // Faces that share an edge, both seen.
  problem.edges = facesSharingEdges(mesh, [&](std::uint32_t f) { return !problem.candidates[f].empty(); });
  return solvePottsByAlphaExpansion(problem, options.max_cycles);
}

std::vector<int> nearestViewPerFace(const TriangleMesh& mesh, const std::vector<FrameView>& views,
                                    const std::vector<std::vector<FaceView>>& visible) {
  std::vector<int> label(visible.size(), kNoView);
  for (size_t f = 0; f < visible.size(); ++f) {
    const auto& [a, b, c] = mesh.faces[f];
    const Eigen::Vector3d centroid = (mesh.positions[a] + mesh.positions[b] + mesh.positions[c]).cast<double>() / 3;
    double nearest = std::numeric_limits<double>::infinity();
    for (const FaceView& candidate : visible[f]) {
      const double distance = (views[candidate.view].world_from_camera.translation - centroid).norm();
      if (distance < nearest) {
        nearest = distance;
        label[f] = static_cast<int>(candidate.view);
      }
    }
  }
  return label;
}

}  // namespace hullmap
