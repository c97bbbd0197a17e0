// SPDX-License-Identifier: GPL-3.0-or-later
#include "selection/view_selection.h"

#include <limits>

namespace hullmap {

std::vector<int> largestViewPerFace(const std::vector<std::vector<FaceView>>& visible) {
  std::vector<int> label(visible.size(), kNoView);
  for (size_t f = 0; f < visible.size(); ++f) {
    float largest = 0;
    for (const FaceView& candidate : visible[f]) {
      if (candidate.projected_area_px2 > largest) {
        largest = candidate.projected_area_px2;
        label[f] = static_cast<int>(candidate.view);
      }
    }
  }
  return label;
}

std::vector<int> nearestViewPerFace(const TriangleMesh& mesh, const std::vector<TextureView>& views,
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
