// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "camera/flat_port.h"
#include "dense_stereo/refractive_stereo.h"

namespace hullmap::cli {

struct StereoDiveOptions {
  std::string dive;
  std::string output;  // the folder of depth maps
  RefractiveStereoOptions stereo;
};

// The depth maps of every frame of a dive (`hullmap stereo DIVE`): the dive
// loaded through loadDive (refused whole if `dive check` would refuse it),
// every output path checked before any frame is computed, each frame seen
// through its own water (the CTD log's at its time), frames done before
// skipped. A frame that fails is named and the others go on; the run ends
// with a summary and throws if any failed.
void runStereoDive(const StereoDiveOptions& options);

// The largest difference between two media's indices (air, port and water
// of every channel).
double largestIndexDifference(const Media& a, const Media& b);

// Runs of consecutive frames that can share one matcher: a run ends where
// a frame's indices differ from its run's first frame's by more than
// `tolerance`. Each run is a list of positions in `media`.
std::vector<std::vector<size_t>> groupByWater(const std::vector<Media>& media, double tolerance);

// Which of a dive's `frames` frames have their depth map and confidence map
// in `folder` already, each read back whole as this command writes them
// (float32, one channel, `width` x `height`). A file that stands alone or
// does not read back (a crash between the two renames, a file of the
// user's with the same name) is never replaced: InputError naming every
// such file, before any work.
std::vector<bool> framesDone(const std::string& folder, size_t frames, int width, int height);

// "DIR/left_000012": the stem of frame 12's outputs (the names of the
// simulator's ground truth).
std::string depthMapStem(const std::string& folder, size_t frame);

}  // namespace hullmap::cli
