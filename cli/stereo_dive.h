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

// Which of a dive's `frames` frames have their depth map and confidence map
// in `folder` already, each read back whole as this command writes them
// (float32, one channel, `width` x `height`). A file that stands alone or
// does not read back (a crash between the two renames, a file of the
// user's with the same name) is never replaced: InputError naming every
// such file, before any work.
std::vector<bool> framesDone(const std::string& folder, size_t frames, int width, int height);

}  // namespace hullmap::cli
