// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hullmap {

// The two kinds of calibration board. A checkerboard must be seen whole:
// its corners are numbered by their place in the grid. A ChArUco board
// (Garrido-Jurado et al. 2014; OpenCV's aruco module) carries an ArUco
// marker in every white square, so that each corner is known by the
// markers beside it and a board cut by the image's edge still counts:
// the corners of a wide-angle image, where a port distorts most, are
// covered by partial views.
enum class BoardKind { kCheckerboard, kCharuco };

// A planar board of inner_columns x inner_rows inner corners, so
// (inner_columns + 1) x (inner_rows + 1) squares.
struct BoardGeometry {
  int inner_columns = 9;
  int inner_rows = 6;
  double square_m = 0.04;
  BoardKind kind = BoardKind::kCheckerboard;
  double marker_m = 0;     // ChArUco: a marker's side, less than a square's
  std::string dictionary;  // ChArUco: one of OpenCV's predefined dictionaries, e.g. "DICT_4X4_50"

  int cornerCount() const { return inner_columns * inner_rows; }
  // A checkerboard whose inner counts are both even or both odd: its
  // squares' colours do not tell its two ends apart.
  bool looksAlikeTurnedHalfRound() const {
    return kind == BoardKind::kCheckerboard && (inner_columns + inner_rows) % 2 == 0;
  }
  // "9 x 6 checkerboard" or "10 x 7 ChArUco board" (squares, as ChArUco boards are named).
  std::string description() const;
};

// The board frame: x along the columns, y along the rows, z the board's
// normal (x cross y). Inner corner (i, j) lies at (i, j) * square_m and
// has id j * inner_columns + i: row by row, as OpenCV numbers a
// checkerboard's corners for patternSize (inner_columns, inner_rows) and a
// ChArUco board's corners (whose own frame starts one square further out).
std::vector<Eigen::Vector3d> boardCorners(const BoardGeometry& board);
std::vector<int> allCornerIds(const BoardGeometry& board);  // 0 to cornerCount() - 1

// A board given on the command line: "checkerboard:9x6" (inner corners,
// columns x rows) or "charuco:10x7" (squares, columns x rows, with the
// marker side and dictionary), its square side in metres. Throws
// InputError naming what is wrong.
BoardGeometry parseBoardSpec(const std::string& spec, double square_m, double marker_m = 0,
                             const std::string& dictionary = "");
// The spec parseBoardSpec reads back as this board (without its sizes).
std::string boardSpec(const BoardGeometry& board);

}  // namespace hullmap
