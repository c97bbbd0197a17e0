// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <string>
#include <vector>

#include "camera/refractive_camera.h"
#include "dataset/dive.h"
#include "dataset/image_file.h"

namespace hullmap {

struct DiveProblem {
  std::string file;    // the file the problem is in or about
  std::string reason;
};

// Everything wrong with a dive folder, without changing it: a dive.json
// that does not parse, a rig or CTD log that does not load, images that are
// missing, unreadable, truncated, of another size than the rig's camera or
// of another encoding or bit depth than dive.json says, timestamps that
// repeat or go back, frames outside the CTD log, and paths that escape the
// folder. Empty when the dive is sound.
std::vector<DiveProblem> checkDive(const std::string& folder);

// What is wrong with an image of this shape as one of `dive`'s frames seen
// by `camera` (null: the rig did not load): its size against the camera's,
// its channels against the encoding, its bit depth against dive.json's.
// Empty when it fits.
std::vector<std::string> frameImageProblems(const ImageFileInfo& info, const Dive& dive,
                                            const RefractiveCamera* camera);

}  // namespace hullmap
