// SPDX-License-Identifier: GPL-3.0-or-later
#include "stereo_dive.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "camera/media_groups.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_check.h"
#include "core/progress.h"
#include "dataset/depth_map_file.h"
#include "dataset/image_file.h"
#include "dataset/loaded_dive.h"

namespace hullmap::cli {
namespace {

bool exists(const std::string& path) {
  std::error_code error;
  return std::filesystem::symlink_status(path, error).type() != std::filesystem::file_type::not_found;
}

}  // namespace

std::vector<bool> framesDone(const std::string& folder, size_t frames, int width, int height) {
  std::vector<bool> done(frames, false);
  std::string conflicts;
  for (size_t k = 0; k < frames; ++k) {
    const std::string stem = depthMapStem(folder, k);
    const std::string depth = stem + ".tiff", confidence = stem + "_confidence.tiff";
    const bool has_depth = exists(depth), has_confidence = exists(confidence);
    if (!has_depth && !has_confidence) continue;
    std::string problems;
    if (has_depth != has_confidence) {
      problems += "\n  " + (has_depth ? depth : confidence) + ": exists without " + (has_depth ? confidence : depth);
    }
    for (const std::string& path : {depth, confidence}) {
      if (!exists(path)) continue;
      if (const std::string problem = depthMapFileProblem(path, width, height); !problem.empty()) {
        problems += "\n  " + path + ": " + problem;
      }
    }
    if (problems.empty()) done[k] = true;
    conflicts += problems;
  }
  if (!conflicts.empty()) {
    throw InputError(folder + ": files that are no finished frame's depth and confidence maps stand where this run "
                     "would write (remove them to compute their frames again):" + conflicts);
  }
  return done;
}

void runStereoDive(const StereoDiveOptions& options) {
  const LoadedDive loaded = loadDive(options.dive);
  printWarnings(loaded.warnings);
  const size_t frames = loaded.dive.frames.size();
  const ImageSize& size = loaded.rig.left.imageSize();
  prepareOutputFolder(options.output);
  const std::vector<bool> done = framesDone(options.output, frames, size.width, size.height);
  std::vector<size_t> todo;
  for (size_t k = 0; k < frames; ++k) {
    if (!done[k]) todo.push_back(k);
  }
  std::fprintf(stderr, "stereo: %zu of %zu frames to do (%zu done before)\n", todo.size(), frames, frames - todo.size());
  if (todo.empty()) return;

  // Each frame's water (a CTD log gives every frame its own). A matcher
  // takes about 0.5 s to build (pseudo-rectification and the epipolar
  // curves' fit), as long as two or three frames' matching, so frames are
  // grouped in time order and a new one is built only where the indices
  // have moved beyond kSharedModelIndexTolerance: a CTD log changes slowly, and a dive
  // whose water warms by 2 K needs about 20 of them, not one per frame. A
  // cache keyed by the indices themselves would not do: interpolated
  // indices never repeat exactly.
  optics::Warnings warnings;
  std::vector<Media> media;
  for (size_t k : todo) {
    // Only a CTD log's water is new here; the dive's own was warned about
    // when it loaded.
    const std::optional<Media> water = loaded.mediaAt(k, loaded.ctd ? &warnings : nullptr);
    media.push_back(water ? *water : loaded.rig.left.media());
  }
  for (std::string& warning : warnings) warning = loaded.path(loaded.dive.ctd_log) + ": " + warning;
  printWarnings(warnings);
  const std::vector<std::vector<size_t>> groups = groupByWater(media, kSharedModelIndexTolerance);
  if (groups.size() > 1) std::fprintf(stderr, "stereo: the water changes over the dive: %zu matchers\n", groups.size());

  Progress progress("stereo", static_cast<long>(todo.size()));
  std::atomic<long> valid_pixels{0}, pixels{0}, written{0};
  std::vector<std::string> failures(todo.size());
  const int nested = omp_get_max_active_levels();
  omp_set_max_active_levels(1);  // the matcher inside each frame runs on its frame's thread
  // Two frames at a time whatever the cores: each holds its matcher's
  // workspace, 0.3 GB at 1024 x 768 and 128 disparities.
  std::vector<MatchingWorkspace> workspaces(2);
  for (const std::vector<size_t>& group : groups) {
    // A matcher that cannot be built (a depth range that is none, a rig
    // that cannot be pseudo-rectified) ends the run: it is the options' or
    // the rig's fault, not a frame's.
    const RefractiveStereo stereo(loaded.optics ? withMedia(loaded.rig, media[group.front()]) : loaded.rig,
                                  options.stereo);
#pragma omp parallel for schedule(dynamic, 1) num_threads(2)
    for (size_t g = 0; g < group.size(); ++g) {
      const size_t n = group[g], k = todo[n];
      try {
        const cv::Mat left = loaded.readImage(k, true), right = loaded.readImage(k, false);
        const StereoDepth result = stereo.compute(left, right, &workspaces[omp_get_thread_num()]);
        const std::string stem = depthMapStem(options.output, k);
        // Both written whole or not at all; the two renames follow each
        // other, and a crash between them leaves a confidence map alone,
        // which the next run names instead of trusting.
        writeImageFile(stem + "_confidence.tiff", result.confidence, ExistingFile::kKeep);
        writeImageFile(stem + ".tiff", result.depth, ExistingFile::kKeep);
        valid_pixels += cv::countNonZero(result.depth > 0);
        pixels += static_cast<long>(result.depth.total());
        ++written;
      } catch (const std::exception& error) {
        failures[n] = error.what();
      }
#pragma omp critical
      progress.advance();
    }
  }
  omp_set_max_active_levels(nested);
  progress.finish();

  std::string failed_frames;
  size_t failed = 0;
  for (size_t n = 0; n < todo.size(); ++n) {
    if (failures[n].empty()) continue;
    std::fprintf(stderr, "stereo: frame %zu (%s) not done: %s\n", todo[n], loaded.dive.frames[todo[n]].left.c_str(),
                 failures[n].c_str());
    failed_frames += (failed++ > 0 ? ", " : "") + std::to_string(todo[n]);
  }
  std::printf("%s: %ld depth maps written, depth for %.1f %% of their pixels", options.output.c_str(), written.load(),
              pixels > 0 ? 100.0 * valid_pixels / pixels : 0.0);
  if (failed > 0) std::printf("; %zu of %zu frames failed", failed, todo.size());
  std::printf("\n");
  if (failed > 0) {
    throw RuntimeFailure(options.dive + ": " + std::to_string(failed) + " of " + std::to_string(todo.size()) +
                         " frames failed (frames " + failed_frames + "); run again to retry them");
  }
}

}  // namespace hullmap::cli
