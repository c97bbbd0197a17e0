// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/checkerboard.h"

#include <cmath>
#include <regex>

#include "core/error.h"

namespace hullmap {

std::vector<Eigen::Vector3d> checkerboardCorners(const CheckerboardGeometry& board) {
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(static_cast<size_t>(board.inner_columns * board.inner_rows));
  for (int j = 0; j < board.inner_rows; ++j) {
    for (int i = 0; i < board.inner_columns; ++i) corners.emplace_back(i * board.square_m, j * board.square_m, 0);
  }
  return corners;
}

CheckerboardGeometry parseBoardSpec(const std::string& spec, double square_m) {
  const std::regex pattern(R"(checkerboard:(\d+)x(\d+))");
  std::smatch match;
  if (!std::regex_match(spec, match, pattern)) {
    throw InputError("--board '" + spec + "': expected checkerboard:COLUMNSxROWS (inner corners), e.g. checkerboard:9x6");
  }
  CheckerboardGeometry board{std::stoi(match[1]), std::stoi(match[2]), square_m};
  // Fewer than three corners a side leave the detector nothing to order.
  if (board.inner_columns < 3 || board.inner_rows < 3 || board.inner_columns > 100 || board.inner_rows > 100) {
    throw InputError("--board '" + spec + "': a checkerboard needs 3 to 100 inner corners a side");
  }
  // With one count odd and the other even, the squares' colours tell the
  // board's two ends apart; otherwise it looks the same turned half round
  // and a detector could number its corners from either end.
  if ((board.inner_columns + board.inner_rows) % 2 == 0) {
    throw InputError("--board '" + spec + "': a board whose inner corner counts are both odd or both even looks "
                     "the same turned half round; use one with an odd and an even count (e.g. 9x6)");
  }
  if (!(std::isfinite(square_m) && square_m > 0 && square_m < 1)) {
    throw InputError("--square-m must be a square's side in metres, more than 0 and less than 1");
  }
  return board;
}

}  // namespace hullmap
