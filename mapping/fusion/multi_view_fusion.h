// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "fusion/fusion_frame.h"

namespace hullmap {

struct FusionOptions {
  int min_views = 2;                        // frames whose depth maps must agree on a point
  double max_relative_depth_error = 0.01;   // |z_other - z_projected| / z_projected
  double max_normal_angle_rad = 10.0 * 3.14159265358979323846 / 180.0;
  // smoothDepthForNormals. The matcher's depth errors are correlated over
  // tens of pixels: on frame 5 of the demo dive, normals from its depth
  // smoothed over radius 8 px lie a median 12 degrees from the true depth's
  // (radius 16: 5.8, 32: 2.2, 99 % within 10 degrees).
  int normal_radius_px = 32;
  int colour_views = 5;                     // the best-weighted views colours are sampled from
  // A seed is projected into at most this many other frames that see it,
  // nearest first: a point seen by forty frames gains little from the
  // thirtieth, and each costs a projection.
  int max_neighbour_frames = 12;
  // A seed in a cube of this side that holds a point already starts none:
  // the pixels a point's projections missed (rounding to the nearest pixel
  // misses some in every frame) would otherwise each start a point of
  // their own, and fusion would project several times for each voxel of
  // the cloud. 0: every seed starts one.
  double covered_voxel_m = 0.001;
};

// A point that several frames' depth maps agree on, before the voxel
// merge, the outlier filter and the normals of the cloud.
struct MergedObservation {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Eigen::Vector3f depth_normal = Eigen::Vector3f::Zero();  // the depth maps' mean normal (world, unit)
  Eigen::Vector3f towards_cameras = Eigen::Vector3f::Zero();  // sum of unit vectors to the cameras that saw it
  std::array<float, 3> rgb{};  // 0 to 255
  float confidence = 0;        // the mean of its observations'
  float weight = 0;            // the sum of its observations' inverse depth variances (arbitrary unit)
  std::uint16_t views = 0;
};

struct FusionCounts {
  long seeds = 0;            // pixels tried as the start of a point
  long covered = 0;          // seeds in a voxel that held a point already
  long fused = 0;            // points made
  long pixels_fused = 0;     // depth pixels merged into them
  long too_few_views = 0;    // seeds no other frame agreed with often enough
  // Why the other frames a seed was projected into did not agree:
  long projections = 0;      // the seed landed inside the frame's image
  long taken = 0;            // on a pixel another point had taken, or one without depth
  long depth_differs = 0;
  long normal_differs = 0;

  FusionCounts& operator+=(const FusionCounts& other);
};

// Multi-view consistent fusion after COLMAP's stereo_fusion (Schoenberger
// et al., ECCV 2016), through the exact refractive model instead of a
// pinhole matrix. Each depth pixel not yet used, taken frame by frame in
// order, starts a point: its world position is projected into the other
// frames that see it, nearest first, up to max_neighbour_frames (the exact
// forward projection of the green channel), and a frame agrees where the
// pixel it lands on has a depth within max_relative_depth_error of the projected depth and a
// normal within max_normal_angle_rad. With min_views agreeing frames (its
// own counted) the observations are merged into one point, each weighted
// by its confidence over its depth variance (a stereo depth's variance
// grows with z^4: sigma_z = z^2 sigma_d / (f b)), and their pixels are not
// used again. Colours are sampled per channel where that channel's own
// projection lands (so the port's chromatic aberration does not smear
// them), in the colour_views best-weighted frames, and their median kept.
//
// Only seeds whose world position lies in `seed_box` start points (a
// tile's share); `frames` must hold every frame that may see the box, and
// `footprints` their world boxes. `used` (one mask per frame, the frames'
// size) carries which pixels are taken.
std::vector<MergedObservation> fuseRegion(const std::vector<const FusionFrame*>& frames,
                                          const std::vector<Eigen::AlignedBox3f>& footprints,
                                          std::vector<cv::Mat1b>& used, const Eigen::AlignedBox3f& seed_box,
                                          const FusionOptions& options, FusionCounts& counts);

}  // namespace hullmap
