// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/dive_fusion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "camera/media_groups.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_check.h"
#include "core/progress.h"
#include "dataset/depth_map_file.h"
#include "dataset/fused_cloud.h"
#include "dataset/loaded_dive.h"
#include "dataset/trajectory.h"
#include "fusion/cloud_filters.h"
#include "fusion/voxel_merge.h"

namespace hullmap {
namespace {

// A pose belongs to a frame when their times differ by less than this: a
// tenth of the time between frames at 100 frames a second.
constexpr double kPoseTimeTolerance = 1e-3;
// Every this many pixels in each direction are placed to find a frame's
// footprint, which is then widened by kFootprintSlackM for what lies between.
constexpr int kFootprintStep = 8;
constexpr double kFootprintSlackM = 0.01;
// Frames kept loaded between tiles: about 12 MB each at 1024 x 768 (depth,
// smoothed depth, confidence, colour), 1.2 GB in all, whatever the dive's
// length.
constexpr size_t kFramesKept = 100;

std::vector<RigidTransform> posesOfFrames(const LoadedDive& loaded, const std::string& path) {
  const std::vector<StampedPose> poses = parseTum(readFile(path), path);
  std::vector<RigidTransform> world_from_camera;
  std::string missing;
  size_t missing_count = 0;
  for (size_t k = 0; k < loaded.dive.frames.size(); ++k) {
    const double t = loaded.dive.frames[k].timestamp_s;
    const auto after = std::lower_bound(poses.begin(), poses.end(), t,
                                        [](const StampedPose& pose, double time) { return pose.timestamp_s < time; });
    const StampedPose* nearest = nullptr;
    for (auto candidate : {after, after == poses.begin() ? after : after - 1}) {
      if (candidate == poses.end()) continue;
      if (!nearest || std::abs(candidate->timestamp_s - t) < std::abs(nearest->timestamp_s - t)) nearest = &*candidate;
    }
    if (!nearest || std::abs(nearest->timestamp_s - t) > kPoseTimeTolerance) {
      if (missing_count++ < 10) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
      continue;
    }
    const RigidTransform& pose = nearest->world_from_camera;
    if (!pose.translation.allFinite() || !pose.rotation.coeffs().allFinite()) {
      throw InputError(path + ": the pose of frame " + std::to_string(k) + " is not finite");
    }
    world_from_camera.push_back(pose);
  }
  if (missing_count > 0) {
    throw InputError(path + ": no pose within 1 ms of " + std::to_string(missing_count) + " of the dive's " +
                     std::to_string(loaded.dive.frames.size()) + " frames (frames " + missing +
                     (missing_count > 10 ? ", ..." : "") + ")");
  }
  return world_from_camera;
}

// Every frame's depth and confidence map exists; InputError listing those missing.
void checkDepthMapsPresent(const std::string& folder, size_t frames) {
  std::string missing;
  size_t count = 0;
  for (size_t k = 0; k < frames; ++k) {
    const std::string stem = depthMapStem(folder, k);
    for (const std::string& path : {stem + ".tiff", stem + "_confidence.tiff"}) {
      std::FILE* file = std::fopen(path.c_str(), "rb");
      if (file) {
        std::fclose(file);
        continue;
      }
      if (count++ < 10) missing += "\n  " + path;
    }
  }
  if (count > 0) {
    throw InputError(folder + ": " + std::to_string(count) + " depth or confidence maps missing (run `hullmap stereo` "
                     "for their frames):" + missing + (count > 10 ? "\n  ..." : ""));
  }
}

// The left image of a frame as 8-bit BGR: Bayer raw demosaiced, grey repeated.
cv::Mat3b colourImage(const LoadedDive& loaded, size_t frame) {
  cv::Mat raw = loaded.readImage(frame, true);
  if (raw.depth() == CV_16U) raw.convertTo(raw, CV_8U, 1.0 / 257);
  cv::Mat3b colour;
  switch (loaded.dive.encoding) {
    case ImageEncoding::kRgb: colour = raw; break;
    case ImageEncoding::kMono: cv::cvtColor(raw, colour, cv::COLOR_GRAY2BGR); break;
    case ImageEncoding::kBayerRggb: cv::cvtColor(raw, colour, cv::COLOR_BayerRGGB2BGR); break;
    case ImageEncoding::kBayerBggr: cv::cvtColor(raw, colour, cv::COLOR_BayerBGGR2BGR); break;
    case ImageEncoding::kBayerGrbg: cv::cvtColor(raw, colour, cv::COLOR_BayerGRBG2BGR); break;
    case ImageEncoding::kBayerGbrg: cv::cvtColor(raw, colour, cv::COLOR_BayerGBRG2BGR); break;
  }
  return colour;
}

// The world's tiles that hold some frame's footprint, in order.
std::vector<Eigen::Vector3i> occupiedTiles(const std::vector<Eigen::AlignedBox3f>& footprints, double tile_m) {
  std::vector<Eigen::Vector3i> cells;
  for (const Eigen::AlignedBox3f& box : footprints) {
    if (box.isEmpty()) continue;
    const Eigen::Vector3i low = (box.min().cast<double>() / tile_m).array().floor().cast<int>();
    const Eigen::Vector3i high = (box.max().cast<double>() / tile_m).array().floor().cast<int>();
    for (int x = low.x(); x <= high.x(); ++x) {
      for (int y = low.y(); y <= high.y(); ++y) {
        for (int z = low.z(); z <= high.z(); ++z) cells.emplace_back(x, y, z);
      }
    }
  }
  const auto before = [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::sort(cells.begin(), cells.end(), before);
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

FusedPoint toFusedPoint(const MergedObservation& point, const Eigen::Vector3f& normal) {
  FusedPoint fused;
  fused.position = point.position;
  fused.normal = normal;
  for (int c = 0; c < 3; ++c) {
    fused.rgb[c] = static_cast<std::uint8_t>(std::clamp(std::lround(point.rgb[c]), 0l, 255l));
  }
  fused.confidence = point.confidence;
  fused.views = point.views;
  return fused;
}

void checkOptions(const DiveFusionOptions& options) {
  if (options.fusion.min_views < 1) throw InputError("--min-views must be at least 1");
  if (!(options.voxel_m >= 0 && options.voxel_m <= 0.1)) throw InputError("--voxel-m must be 0 to 0.1 m");
  if (!(options.tile_m >= 0.05 && options.tile_m <= 100)) throw InputError("--tile-m must be 0.05 to 100 m");
}

}  // namespace

DiveFusionSummary fuseDive(const DiveFusionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  checkOptions(options);
  const LoadedDive loaded = loadDive(options.dive);
  const size_t frame_count = loaded.dive.frames.size();
  const std::vector<RigidTransform> poses = posesOfFrames(loaded, options.poses);
  checkDepthMapsPresent(options.depth_folder, frame_count);
  checkNewFile(options.output);
  const ImageSize& size = loaded.rig.left.imageSize();

  // One camera and table of rays per run of frames in alike water.
  std::vector<Media> media;
  for (size_t k = 0; k < frame_count; ++k) {
    const std::optional<Media> water = loaded.mediaAt(k, nullptr);
    media.push_back(water ? *water : loaded.rig.left.media());
  }
  std::vector<std::shared_ptr<const RefractiveCamera>> camera_of(frame_count);
  std::vector<std::shared_ptr<const PixelRays>> rays_of(frame_count);
  for (const std::vector<size_t>& group : groupByWater(media, kSharedModelIndexTolerance)) {
    auto camera = std::make_shared<const RefractiveCamera>(
        loaded.optics ? withMedia(loaded.rig, media[group.front()]).left : loaded.rig.left);
    auto rays = std::make_shared<const PixelRays>(*camera, Channel::kGreen);
    for (size_t k : group) {
      camera_of[k] = camera;
      rays_of[k] = rays;
    }
  }
  const auto frameWithDepth = [&](size_t k) {
    FusionFrame frame;
    frame.world_from_camera = poses[k];
    frame.camera_from_world = poses[k].inverse();
    frame.camera = camera_of[k];
    frame.rays = rays_of[k];
    const std::string stem = depthMapStem(options.depth_folder, k);
    frame.depth = readDepthMapFile(stem + ".tiff", size.width, size.height);
    return frame;
  };

  DiveFusionSummary summary;
  summary.frames = frame_count;
  // Each frame's footprint, reading its depth map once.
  std::vector<Eigen::AlignedBox3f> footprints(frame_count);
  {
    Progress progress("fuse: footprints", static_cast<long>(frame_count));
    for (size_t k = 0; k < frame_count; ++k) {
      const FusionFrame frame = frameWithDepth(k);
      summary.depth_pixels += cv::countNonZero(frame.depth > 0);
      footprints[k] = worldFootprint(frame, kFootprintStep);
      if (!footprints[k].isEmpty()) {
        footprints[k].min().array() -= static_cast<float>(kFootprintSlackM);
        footprints[k].max().array() += static_cast<float>(kFootprintSlackM);
      }
      progress.advance();
    }
  }

  const std::vector<Eigen::Vector3i> cells = occupiedTiles(footprints, options.tile_m);
  FusionOptions fusion = options.fusion;
  fusion.covered_voxel_m = options.voxel_m;
  FusedCloudWriter writer(options.output, {"hullmap fused cloud: world frame, metres",
                                           "dive " + options.dive + ", poses " + options.poses});
  // Frames stay loaded from tile to tile (neighbouring tiles share most of
  // theirs) up to kFramesKept; beyond it those unused longest go.
  std::map<size_t, FusionFrame> loaded_frames;
  std::map<size_t, size_t> last_used;  // frame -> the last tile that needed it
  Progress progress("fuse: tiles", static_cast<long>(cells.size()));
  for (size_t tile_index = 0; tile_index < cells.size(); ++tile_index) {
    const Eigen::Vector3i& cell = cells[tile_index];
    const auto tile_start = std::chrono::steady_clock::now();
    const Eigen::Vector3f low = (cell.cast<double>() * options.tile_m).cast<float>();
    const Eigen::AlignedBox3f core(low, low + Eigen::Vector3f::Constant(static_cast<float>(options.tile_m)));

    std::vector<size_t> seeing;
    for (size_t k = 0; k < frame_count; ++k) {
      if (footprints[k].intersects(core)) seeing.push_back(k);
    }
    size_t to_load = 0;
    for (size_t k : seeing) {
      last_used[k] = tile_index;
      to_load += loaded_frames.count(k) == 0 ? 1 : 0;
    }
    while (loaded_frames.size() + to_load > kFramesKept) {
      // The loaded frame this tile does not need that was needed longest ago.
      auto oldest = loaded_frames.end();
      for (auto it = loaded_frames.begin(); it != loaded_frames.end(); ++it) {
        if (last_used[it->first] == tile_index) continue;
        if (oldest == loaded_frames.end() || last_used[it->first] < last_used[oldest->first]) oldest = it;
      }
      if (oldest == loaded_frames.end()) break;
      loaded_frames.erase(oldest);
    }
    std::vector<const FusionFrame*> frames;
    std::vector<Eigen::AlignedBox3f> frame_footprints;
    std::vector<cv::Mat1b> used;
    for (size_t k : seeing) {
      auto found = loaded_frames.find(k);
      if (found == loaded_frames.end()) {
        FusionFrame frame = frameWithDepth(k);
        frame.confidence = readDepthMapFile(depthMapStem(options.depth_folder, k) + "_confidence.tiff", size.width,
                                            size.height);
        frame.colour = colourImage(loaded, k);
        smoothDepthForNormals(frame, options.fusion.normal_radius_px);
        found = loaded_frames.emplace(k, std::move(frame)).first;
      }
      frames.push_back(&found->second);
      frame_footprints.push_back(footprints[k]);
      used.emplace_back(size.height, size.width, static_cast<unsigned char>(0));
    }

    TileSummary tile;
    const auto since = [](std::chrono::steady_clock::time_point t) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    tile.seconds_loading = since(tile_start);
    const auto fusing_start = std::chrono::steady_clock::now();
    tile.cell = cell;
    tile.frames = frames.size();
    FusionCounts counts;
    const std::vector<MergedObservation> fused =
        fuseRegion(frames, frame_footprints, used, core, fusion, counts);
    tile.seconds_fusing = since(fusing_start);
    const auto filtering_start = std::chrono::steady_clock::now();
    tile.seeds = counts.seeds;
    tile.fused = counts.fused;
    const std::vector<MergedObservation> merged = mergeVoxels(fused, options.voxel_m);
    tile.after_voxels = static_cast<long>(merged.size());
    const FilteredCloud filtered = filterCloud(merged, options.filters);
    std::vector<FusedPoint> points;
    for (size_t i = 0; i < merged.size(); ++i) {
      if (filtered.inlier[i]) points.push_back(toFusedPoint(merged[i], filtered.normal[i]));
    }
    tile.outliers = static_cast<long>(merged.size() - points.size());
    tile.seconds_filtering = since(filtering_start);
    writer.append(points);
    tile.kept = static_cast<long>(points.size());
    tile.seconds = since(tile_start);
    summary.counts += counts;
    summary.tiles.push_back(tile);
    progress.advance();
  }
  progress.finish();
  if (writer.pointsWritten() == 0) {
    throw InputError(options.depth_folder + ": no point that " + std::to_string(options.fusion.min_views) +
                     " frames agree on: nothing to write (are the poses those of this dive?)");
  }
  writer.finish();
  summary.points = static_cast<long>(writer.pointsWritten());
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace hullmap
