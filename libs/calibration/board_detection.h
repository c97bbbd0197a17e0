// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "calibration/board.h"
#include "camera/channel.h"
#include "camera/lens.h"

namespace hullmap {

// The board as found in one image.
struct BoardView {
  std::string image;  // the file
  ImageSize size;
  // The inner corners found: each one's pixel (OpenCV's convention: (0, 0)
  // is the centre of the top-left pixel) and its id among boardCorners.
  // A checkerboard's are all of them in order; a ChArUco board's those it
  // could find, in order of id.
  std::vector<Eigen::Vector2d> corners;
  std::vector<int> ids;
};

// The corners two views of one board share, in order of id: what
// OpenCV's stereo calibration takes.
struct SharedCorners {
  std::vector<int> ids;
  std::vector<Eigen::Vector2d> first, second;
};
SharedCorners sharedCorners(const BoardView& first, const BoardView& second);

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

// The board's inner corners in an 8-bit grey image, or nothing; the view's
// image and size are left to the caller.
// - Checkerboards: OpenCV's sector-based detector
//   (findChessboardCornersSB), which unlike the classic detector copes with
//   the dark and noisy backgrounds of underwater images; only whole boards.
// - ChArUco boards: OpenCV's marker detector, then the corners between the
//   markers found (interpolateCornersCharuco); a view needs at least
//   kMinimumCharucoCorners of them, over three rows and three columns at
//   least, so that its pose is well determined.
// Both then refine each corner with cornerSubPix's saddle-point search.
inline constexpr int kMinimumCharucoCorners = 8;
std::optional<BoardView> findBoard(const cv::Mat& grey, const BoardGeometry& board);

// A board that looks alike turned half round (board.h) may be numbered
// from either end, and then the two views of a stereo pair, or its colour
// channels, would disagree about the board's pose. Each view of such a
// board is numbered so that its first row runs left to right in the image;
// a view whose rows stand within 30 degrees of the vertical, where that
// rule is ill-conditioned, is numbered as the view before it in the
// sequence runs (the first such view: its first row running down). Views
// of other boards are left as they are.
void numberHalfTurnedBoardsAlike(std::vector<std::optional<BoardView>>& views, const BoardGeometry& board);

// Whether corners with these ids are enough, and spread widely enough
// over the board, to fix its pose: the rule above.
bool cornersFixAPose(const BoardGeometry& board, const std::vector<int>& ids);

// Every PNG and JPEG image of a folder, in natural order of names (in
// parallel). Images that cannot be read, are not `expected_size` (when
// given), or show no board are listed in `skipped` with the reason; never
// fatal. Colour images are searched in one channel, 16-bit ones scaled to
// 8 bits. Boards that look alike turned half round are numbered alike
// (numberHalfTurnedBoardsAlike).
// Stereo images pair up by their order in the two folders: throws
// InputError naming both counts when they differ.
void requireOnePairPerImage(size_t left_images, size_t right_images);

// `channel`: which colour of a colour image is searched (green unless told).
BoardDetections detectBoards(const std::string& folder, const BoardGeometry& board,
                             const std::optional<ImageSize>& expected_size = std::nullopt,
                             Channel channel = Channel::kGreen);

}  // namespace hullmap
