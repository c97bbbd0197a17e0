// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/multi_view_fusion.h"

#include <algorithm>
#include <cmath>

#include "core/robust_statistics.h"
#include "fusion/voxel_occupancy.h"
#include "restoration/channel_sampling.h"

namespace hullmap {
namespace {

// One frame's vote for a point: its own pixel's point and normal, in the world.
struct Observation {
  size_t frame = 0;  // in `frames`
  int u = 0, v = 0;
  Eigen::Vector3f world_point;
  Eigen::Vector3f world_normal;
  float confidence = 0;
  float weight = 0;
};

// A stereo depth's standard deviation grows with z^2 (sigma_z = z^2
// sigma_d / (f b), one rig for every frame), so its inverse variance with
// 1 / z^4; the matcher's confidence scales it. A floor keeps a
// zero-confidence pixel from vanishing from the mean it agreed with.
float weightOf(float confidence, float depth) {
  const float z2 = depth * depth;
  return std::max(confidence, 0.01f) / (z2 * z2);
}

Eigen::Vector3f toWorld(const RigidTransform& world_from_camera, const Eigen::Vector3f& point) {
  return (world_from_camera.rotation.cast<float>() * point) + world_from_camera.translation.cast<float>();
}

// Each channel's colour where that channel's own projection of `world`
// lands, in the best-weighted observations' frames: the median over them.
std::array<float, 3> sampleColour(const std::vector<const FusionFrame*>& frames,
                                  std::vector<Observation>& observations, const Eigen::Vector3f& world,
                                  int colour_views) {
  std::sort(observations.begin(), observations.end(),
            [](const Observation& a, const Observation& b) { return a.weight > b.weight; });
  constexpr int kBgrIndex[3] = {2, 1, 0};  // of red, green and blue
  std::array<float, 3> rgb{};
  std::vector<float> samples;
  for (int c = 0; c < 3; ++c) {
    samples.clear();
    for (size_t i = 0; i < observations.size() && static_cast<int>(i) < colour_views; ++i) {
      const FusionFrame& frame = *frames[observations[i].frame];
      const Eigen::Vector3d in_camera = frame.camera_from_world * world.cast<double>();
      if (const std::optional<float> value = channelSeenAt(frame.colour, *frame.camera, in_camera, kBgrIndex[c])) {
        samples.push_back(*value);
      }
    }
    // The seed's own pixel when no projection of this channel lands inside
    // the image (a point at the very border).
    if (samples.empty()) {
      const Observation& best = observations.front();
      samples.push_back(frames[best.frame]->colour(best.v, best.u)[kBgrIndex[c]]);
    }
    rgb[c] = static_cast<float>(median(samples));
  }
  return rgb;
}

MergedObservation merge(const std::vector<const FusionFrame*>& frames, std::vector<Observation>& observations,
                        int colour_views) {
  MergedObservation merged;
  Eigen::Vector3f normal_sum = Eigen::Vector3f::Zero();
  float confidence_sum = 0;
  for (const Observation& observation : observations) {
    merged.position += observation.weight * observation.world_point;
    normal_sum += observation.weight * observation.world_normal;
    merged.weight += observation.weight;
    confidence_sum += observation.confidence;
  }
  merged.position /= merged.weight;
  for (const Observation& observation : observations) {
    const Eigen::Vector3f centre = frames[observation.frame]->world_from_camera.translation.cast<float>();
    merged.towards_cameras += (centre - merged.position).normalized();
  }
  // Where no depth map had a normal there, facing the cameras.
  merged.depth_normal = normal_sum.squaredNorm() > 0 ? normal_sum.normalized() : merged.towards_cameras.normalized();
  merged.confidence = confidence_sum / static_cast<float>(observations.size());
  merged.views = static_cast<std::uint16_t>(std::min<size_t>(observations.size(), 65535));
  merged.rgb = sampleColour(frames, observations, merged.position, colour_views);
  return merged;
}

// For each frame, the others nearest first (by their cameras' centres):
// those most alike in viewpoint, whose depth maps a seed's is most likely
// to agree with.
std::vector<std::vector<size_t>> framesByDistance(const std::vector<const FusionFrame*>& frames) {
  std::vector<std::vector<size_t>> order(frames.size());
  for (size_t f = 0; f < frames.size(); ++f) {
    const Eigen::Vector3d centre = frames[f]->world_from_camera.translation;
    for (size_t g = 0; g < frames.size(); ++g) {
      if (g != f) order[f].push_back(g);
    }
    std::stable_sort(order[f].begin(), order[f].end(), [&](size_t a, size_t b) {
      return (frames[a]->world_from_camera.translation - centre).squaredNorm() <
             (frames[b]->world_from_camera.translation - centre).squaredNorm();
    });
  }
  return order;
}

}  // namespace

FusionCounts& FusionCounts::operator+=(const FusionCounts& other) {
  seeds += other.seeds;
  covered += other.covered;
  fused += other.fused;
  pixels_fused += other.pixels_fused;
  too_few_views += other.too_few_views;
  projections += other.projections;
  taken += other.taken;
  depth_differs += other.depth_differs;
  normal_differs += other.normal_differs;
  return *this;
}

std::vector<MergedObservation> fuseRegion(const std::vector<const FusionFrame*>& frames,
                                          const std::vector<Eigen::AlignedBox3f>& footprints,
                                          std::vector<cv::Mat1b>& used, const Eigen::AlignedBox3f& seed_box,
                                          const FusionOptions& options, FusionCounts& counts) {
  const float min_cosine = static_cast<float>(std::cos(options.max_normal_angle_rad));
  const float max_relative_error = static_cast<float>(options.max_relative_depth_error);
  std::vector<MergedObservation> points;
  std::vector<Observation> observations;
  const bool covered_voxels = options.covered_voxel_m > 0;
  VoxelOccupancy covered(covered_voxels ? options.covered_voxel_m : 1.0);
  const std::vector<std::vector<size_t>> neighbours = framesByDistance(frames);
  for (size_t f = 0; f < frames.size(); ++f) {
    const FusionFrame& seed_frame = *frames[f];
    if (!footprints[f].intersects(seed_box)) continue;
    const Eigen::Matrix3f seed_rotation = seed_frame.world_from_camera.rotation.toRotationMatrix().cast<float>();
    const Eigen::Vector3f seed_translation = seed_frame.world_from_camera.translation.cast<float>();
    for (int v = 0; v < seed_frame.depth.rows; ++v) {
      for (int u = 0; u < seed_frame.depth.cols; ++u) {
        if (used[f](v, u)) continue;
        const std::optional<Eigen::Vector3f> seed_point = seed_frame.cameraPoint(u, v);
        if (!seed_point) continue;
        const Eigen::Vector3f seed_world = seed_rotation * *seed_point + seed_translation;
        if (!seed_box.contains(seed_world)) continue;
        ++counts.seeds;
        used[f](v, u) = 1;
        if (covered_voxels && covered.contains(seed_world)) {
          ++counts.covered;
          continue;
        }
        // Near a hole in the depth map there may be no normal: then only
        // the depths are compared.
        const std::optional<Eigen::Vector3f> seed_normal = seed_frame.cameraNormal(u, v);
        const Eigen::Vector3f seed_world_normal = seed_normal ? Eigen::Vector3f(seed_rotation * *seed_normal)
                                                              : Eigen::Vector3f::Zero();
        observations.clear();
        const float seed_confidence = seed_frame.confidence(v, u);
        observations.push_back({f, u, v, seed_world, seed_world_normal, seed_confidence,
                                weightOf(seed_confidence, seed_point->z())});
        int frames_tried = 0;
        for (size_t g : neighbours[f]) {
          if (frames_tried == options.max_neighbour_frames) break;
          if (!footprints[g].contains(seed_world)) continue;
          const FusionFrame& other = *frames[g];
          const Eigen::Vector3d in_other = other.camera_from_world * seed_world.cast<double>();
          const std::optional<Eigen::Vector2d> pixel = other.camera->project(in_other, Channel::kGreen);
          if (!pixel) continue;
          const int x = static_cast<int>(std::lround(pixel->x())), y = static_cast<int>(std::lround(pixel->y()));
          if (x < 0 || y < 0 || x >= other.depth.cols || y >= other.depth.rows) continue;
          ++counts.projections;
          ++frames_tried;
          const float other_depth = other.depth(y, x);
          if (used[g](y, x) || !(other_depth > 0)) {
            ++counts.taken;
            continue;
          }
          const float projected_depth = static_cast<float>(in_other.z());
          if (!(std::abs(other_depth - projected_depth) <= max_relative_error * projected_depth)) {
            ++counts.depth_differs;
            continue;
          }
          const std::optional<Eigen::Vector3f> other_normal = other.cameraNormal(x, y);
          const Eigen::Vector3f other_world_normal =
              other_normal ? Eigen::Vector3f(other.world_from_camera.rotation.cast<float>() * *other_normal)
                           : Eigen::Vector3f::Zero();
          if (seed_normal && other_normal && other_world_normal.dot(seed_world_normal) < min_cosine) {
            ++counts.normal_differs;
            continue;
          }
          const std::optional<Eigen::Vector3f> other_point = other.cameraPoint(x, y);
          if (!other_point) continue;
          const float other_confidence = other.confidence(y, x);
          observations.push_back({g, x, y, toWorld(other.world_from_camera, *other_point), other_world_normal,
                                  other_confidence, weightOf(other_confidence, other_depth)});
        }
        if (static_cast<int>(observations.size()) < options.min_views) {
          ++counts.too_few_views;
          continue;
        }
        for (const Observation& observation : observations) used[observation.frame](observation.v, observation.u) = 1;
        counts.pixels_fused += static_cast<long>(observations.size());
        points.push_back(merge(frames, observations, options.colour_views));
        if (covered_voxels) covered.insert(points.back().position);
      }
    }
  }
  counts.fused += static_cast<long>(points.size());
  return points;
}

}  // namespace hullmap
