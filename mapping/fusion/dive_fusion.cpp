// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/dive_fusion.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>

#include "core/elapsed.h"
#include "core/error.h"
#include "core/ordered_work.h"
#include "core/output_check.h"
#include "core/progress.h"
#include "dataset/fused_cloud.h"
#include "fusion/cloud_filters.h"
#include "fusion/dive_frames.h"
#include "fusion/frame_cache.h"
#include "fusion/voxel_merge.h"

namespace hullmap {
namespace {

// Every this many pixels in each direction are placed to find a frame's
// footprint, which is then widened by kFootprintSlackM for what lies between.
constexpr int kFootprintStep = 8;
constexpr double kFootprintSlackM = 0.01;
// Frames kept loaded between tiles: about 12 MB each at 1024 x 768 (depth,
// smoothed depth, confidence, colour), 1.2 GB in all, whatever the dive's
// length (more only while the tiles being fused need more).
constexpr size_t kFramesKept = 100;
// Finished tiles waiting for an earlier one to be written: at most this
// many are fused ahead of the next to write.
constexpr size_t kTilesAhead = 8;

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

// A tile's fused, merged and filtered points, ready to write.
struct FusedTile {
  std::vector<FusedPoint> points;
  TileSummary summary;
  FusionCounts counts;
};

// Fuses the cube `cell` from the seeds in it, with every frame whose
// footprint meets it, on the calling thread: its own `used` masks make it
// independent of every other tile.
FusedTile fuseTile(const Eigen::Vector3i& cell, const std::vector<Eigen::AlignedBox3f>& footprints,
                   FrameCache& cache, const DiveFusionOptions& options, const FusionOptions& fusion) {
  const auto tile_start = std::chrono::steady_clock::now();
  const Eigen::Vector3f low = (cell.cast<double>() * options.tile_m).cast<float>();
  const Eigen::AlignedBox3f core(low, low + Eigen::Vector3f::Constant(static_cast<float>(options.tile_m)));
  std::vector<std::shared_ptr<const FusionFrame>> held;  // keeps them loaded while the tile needs them
  std::vector<const FusionFrame*> frames;
  std::vector<Eigen::AlignedBox3f> frame_footprints;
  std::vector<cv::Mat1b> used;
  for (size_t k = 0; k < footprints.size(); ++k) {
    if (!footprints[k].intersects(core)) continue;
    held.push_back(cache.get(k));
    frames.push_back(held.back().get());
    frame_footprints.push_back(footprints[k]);
    used.emplace_back(held.back()->depth.rows, held.back()->depth.cols, static_cast<unsigned char>(0));
  }

  FusedTile tile;
  TileSummary& summary = tile.summary;
  summary.seconds_loading = secondsSince(tile_start);
  summary.cell = cell;
  summary.frames = frames.size();
  const auto fusing_start = std::chrono::steady_clock::now();
  const std::vector<MergedObservation> fused = fuseRegion(frames, frame_footprints, used, core, fusion, tile.counts);
  summary.seconds_fusing = secondsSince(fusing_start);
  const auto filtering_start = std::chrono::steady_clock::now();
  summary.seeds = tile.counts.seeds;
  summary.fused = tile.counts.fused;
  const std::vector<MergedObservation> merged = mergeVoxels(fused, options.voxel_m);
  summary.after_voxels = static_cast<long>(merged.size());
  const FilteredCloud filtered = filterCloud(merged, options.filters);
  for (size_t i = 0; i < merged.size(); ++i) {
    if (filtered.inlier[i]) tile.points.push_back(toFusedPoint(merged[i], filtered.normal[i]));
  }
  summary.outliers = static_cast<long>(merged.size() - tile.points.size());
  summary.kept = static_cast<long>(tile.points.size());
  summary.seconds_filtering = secondsSince(filtering_start);
  summary.seconds = secondsSince(tile_start);
  return tile;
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
    long depth_pixels = 0;
    std::vector<std::exception_ptr> failures(frame_count);  // an InputError naming a file
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : depth_pixels)
    for (long k = 0; k < static_cast<long>(frame_count); ++k) {
      try {
        const FusionFrame frame = dive.withDepth(k);
        depth_pixels += cv::countNonZero(frame.depth > 0);
        footprints[k] = worldFootprint(frame, kFootprintStep);
        if (!footprints[k].isEmpty()) {
          footprints[k].min().array() -= static_cast<float>(kFootprintSlackM);
          footprints[k].max().array() += static_cast<float>(kFootprintSlackM);
        }
      } catch (...) {
        failures[k] = std::current_exception();
      }
#pragma omp critical(fusion_progress)
      progress.advance();
    }
    rethrowFirst(failures);
    summary.depth_pixels = depth_pixels;
  }

  const std::vector<Eigen::Vector3i> cells = occupiedTiles(footprints, options.tile_m);
  FusionOptions fusion = options.fusion;
  fusion.covered_voxel_m = options.voxel_m;
  FusedCloudWriter writer(options.output, {"hullmap fused cloud: world frame, metres",
                                           "dive " + options.dive + ", poses " + options.poses});
  FrameCache cache(dive, options.fusion.normal_radius_px, kFramesKept);
  Progress progress("fuse: tiles", static_cast<long>(cells.size()));
  // Tiles are fused side by side, each on its own, and written in their
  // order: the cloud is the same, byte for byte, on any number of threads.
  OrderedWork<FusedTile> work(cells.size(), kTilesAhead);
#pragma omp parallel
  {
    while (const std::optional<size_t> t = work.take()) {
      try {
        work.finish(*t, fuseTile(cells[*t], footprints, cache, options, fusion), [&](const FusedTile& done) {
          writer.append(done.points);
          summary.counts += done.counts;
          summary.tiles.push_back(done.summary);  // in the tiles' order
          progress.advance();
        });
      } catch (...) {
        work.fail(*t, std::current_exception());
      }
    }
  }
  work.rethrowFirstFailure();
  progress.finish();
  if (writer.pointsWritten() == 0) {
    throw InputError(options.depth_folder + ": no point that " + std::to_string(options.fusion.min_views) +
                     " frames agree on: nothing to write (are the poses those of this dive?)");
  }
  writer.finish();
  summary.points = static_cast<long>(writer.pointsWritten());
  summary.seconds = secondsSince(start);
  return summary;
}

}  // namespace hullmap
