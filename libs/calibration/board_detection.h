// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "calibration/checkerboard.h"
#include "camera/channel.h"
#include "camera/lens.h"

namespace hullmap {

// The board as found in one image.
struct BoardView {
  std::string image;  // the file
  ImageSize size;
  // Each inner corner's pixel (OpenCV's convention: (0, 0) is the centre
  // of the top-left pixel), in checkerboardCorners' order.
  std::vector<Eigen::Vector2d> corners;
};

// An image that gave no view, and why.
struct SkippedImage {
  std::string image;
  std::string reason;
};

struct BoardDetections {
  // One entry per image, in the folder's order: the view, or nothing.
  std::vector<std::optional<BoardView>> views;
  std::vector<SkippedImage> skipped;
  int found() const;
};

// The board's inner corners in an 8-bit grey image, or nothing. OpenCV's
// sector-based detector (findChessboardCornersSB), which unlike the
// classic detector copes with the dark and noisy backgrounds of underwater
// images, then cornerSubPix's saddle-point refinement.
std::optional<std::vector<Eigen::Vector2d>> findCheckerboard(const cv::Mat& grey, const CheckerboardGeometry& board);

// Every PNG and JPEG image of a folder, in natural order of names (in
// parallel). Images that cannot be read, are not `expected_size` (when
// given), or show no board are listed in `skipped` with the reason; never
// fatal. Colour images are searched in one channel, 16-bit ones scaled to
// 8 bits.
// Stereo images pair up by their order in the two folders: throws
// InputError naming both counts when they differ.
void requireOnePairPerImage(size_t left_images, size_t right_images);

// `channel`: which colour of a colour image is searched (green unless told).
BoardDetections detectBoards(const std::string& folder, const CheckerboardGeometry& board,
                             const std::optional<ImageSize>& expected_size = std::nullopt,
                             Channel channel = Channel::kGreen);

}  // namespace hullmap
