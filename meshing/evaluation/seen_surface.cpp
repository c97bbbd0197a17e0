// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/seen_surface.h"

#include <unordered_map>

#include "core/voxel_key.h"
#include "dataset/depth_map_file.h"

namespace hullmap {

std::vector<bool> facesSeenByFrames(const TriangleMesh& mesh, const std::string& depth_folder,
                                    const std::vector<RigidTransform>& world_from_camera,
                                    const RefractiveCamera& camera, int min_frames, double voxel_m) {
  const ImageSize& size = camera.imageSize();
  // Each pixel's ray, once for every frame.
  std::vector<std::optional<Ray>> rays(static_cast<size_t>(size.width) * size.height);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) rays[static_cast<size_t>(v) * size.width + u] = camera.backproject({u, v}, Channel::kGreen);
  }
  struct Count {
    int frames = 0;
    long last_frame = -1;
  };
  std::unordered_map<VoxelKey, Count, VoxelKeyHash> counts;
  std::vector<Eigen::Vector3f> points;
  for (size_t k = 0; k < world_from_camera.size(); ++k) {
    const cv::Mat1f depth = readDepthMapFile(depthMapStem(depth_folder, k) + ".tiff", size.width, size.height);
    points.clear();
    for (int v = 0; v < size.height; ++v) {
      for (int u = 0; u < size.width; ++u) {
        const std::optional<Ray>& ray = rays[static_cast<size_t>(v) * size.width + u];
        if (!ray || !(depth(v, u) > 0)) continue;
        if (const std::optional<Eigen::Vector3d> point = ray->pointAtZ(depth(v, u))) {
          points.push_back((world_from_camera[k] * *point).cast<float>());
        }
      }
    }
    for (const Eigen::Vector3f& point : points) {
      Count& count = counts[voxelKeyOf(point, voxel_m)];
      if (count.last_frame != static_cast<long>(k)) {
        ++count.frames;
        count.last_frame = static_cast<long>(k);
      }
    }
  }
  std::vector<bool> seen(mesh.faces.size(), false);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    const Eigen::Vector3f centroid = (mesh.positions[face[0]] + mesh.positions[face[1]] + mesh.positions[face[2]]) / 3;
    const auto found = counts.find(voxelKeyOf(centroid, voxel_m));
    seen[f] = found != counts.end() && found->second.frames >= min_frames;
  }
  return seen;
}

}  // namespace hullmap
