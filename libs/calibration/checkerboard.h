// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hullmap {

// A planar checkerboard in OpenCV's convention: inner_columns x inner_rows
// inner corners, so (inner_columns + 1) x (inner_rows + 1) squares.
struct CheckerboardGeometry {
  int inner_columns = 9;
  int inner_rows = 6;
  double square_m = 0.04;
};

// The board frame: x along the columns, y along the rows, z the board's
// normal (x cross y). Inner corner (i, j) lies at (i, j) * square_m and is
// index j * inner_columns + i: row by row, as OpenCV numbers the corners
// for patternSize (inner_columns, inner_rows).
std::vector<Eigen::Vector3d> checkerboardCorners(const CheckerboardGeometry& board);

// A board given on the command line: "checkerboard:9x6" (inner corners,
// columns x rows) with its square size in metres. Throws InputError naming
// what is wrong.
CheckerboardGeometry parseBoardSpec(const std::string& spec, double square_m);

}  // namespace hullmap
