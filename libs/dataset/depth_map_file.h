// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace hullmap {

// The depth maps of a dive's frames as `hullmap stereo` writes them and the
// simulator's ground truth holds them: DIR/left_FRAME.tiff (float32, one
// channel, z in the left camera frame in metres, 0 or NaN: none) and
// DIR/left_FRAME_confidence.tiff (float32, 0 to 1).

// "DIR/left_000012": the stem of frame 12's maps.
std::string depthMapStem(const std::string& folder, size_t frame);

// Why `path` is not a whole map of `width` x `height` (float32, one
// channel): "cannot be read", "is not a TIFF file", ...; empty when it is.
std::string depthMapFileProblem(const std::string& path, int width, int height);

// The map in `path`; InputError "PATH: problem" where it is not a whole one.
cv::Mat1f readDepthMapFile(const std::string& path, int width, int height);
// The same, of whatever size it is.
cv::Mat1f readDepthMapFile(const std::string& path);

}  // namespace hullmap
