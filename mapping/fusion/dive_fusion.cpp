// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/dive_fusion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "core/error.h"
#include "core/output_check.h"
#include "core/progress.h"
#include "dataset/fused_cloud.h"
#include "fusion/cloud_filters.h"
#include "fusion/dive_frames.h"
#include "fusion/voxel_merge.h"

namespace hullmap {
namespace {

// Every this many pixels in each direction are placed to find a frame's
// footprint, which is then widened by kFootprintSlackM for what lies between.
constexpr int kFootprintStep = 8;
constexpr double kFootprintSlackM = 0.01;
// Frames kept loaded between tiles: about 12 MB each at 1024 x 768 (depth,
// smoothed depth, confidence, colour), 1.2 GB in all, whatever the dive's
// length.
constexpr size_t kFramesKept = 100;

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
  const DiveFrames dive(options.dive, options.depth_folder, options.poses);
  const size_t frame_count = dive.size();
  checkNewFile(options.output);

  DiveFusionSummary summary;
  summary.frames = frame_count;
  // Each frame's footprint, reading its depth map once.
  std::vector<Eigen::AlignedBox3f> footprints(frame_count);
  {
    Progress progress("fuse: footprints", static_cast<long>(frame_count));
    for (size_t k = 0; k < frame_count; ++k) {
      const FusionFrame frame = dive.withDepth(k);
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
        FusionFrame frame = dive.complete(k);
        smoothDepthForNormals(frame, options.fusion.normal_radius_px);
        found = loaded_frames.emplace(k, std::move(frame)).first;
      }
      frames.push_back(&found->second);
      frame_footprints.push_back(footprints[k]);
      used.emplace_back(found->second.depth.rows, found->second.depth.cols, static_cast<unsigned char>(0));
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
