// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/board.h"

#include <cmath>
#include <regex>

#include "calibration/aruco_dictionary.h"
#include "core/error.h"

namespace hullmap {

std::string BoardGeometry::description() const {
  if (kind == BoardKind::kCharuco) {
    return std::to_string(inner_columns + 1) + " x " + std::to_string(inner_rows + 1) + " ChArUco board (" +
           dictionary + ")";
  }
  return std::to_string(inner_columns) + " x " + std::to_string(inner_rows) + " checkerboard";
}

std::string boardSpec(const BoardGeometry& board) {
  if (board.kind == BoardKind::kCharuco) {
    return "charuco:" + std::to_string(board.inner_columns + 1) + "x" + std::to_string(board.inner_rows + 1);
  }
  return "checkerboard:" + std::to_string(board.inner_columns) + "x" + std::to_string(board.inner_rows);
}

std::vector<Eigen::Vector3d> boardCorners(const BoardGeometry& board) {
  std::vector<Eigen::Vector3d> corners;
  corners.reserve(static_cast<size_t>(board.cornerCount()));
  for (int j = 0; j < board.inner_rows; ++j) {
    for (int i = 0; i < board.inner_columns; ++i) corners.emplace_back(i * board.square_m, j * board.square_m, 0);
  }
  return corners;
}

std::vector<int> allCornerIds(const BoardGeometry& board) {
  std::vector<int> ids(static_cast<size_t>(board.cornerCount()));
  for (size_t id = 0; id < ids.size(); ++id) ids[id] = static_cast<int>(id);
  return ids;
}

BoardGeometry parseBoardSpec(const std::string& spec, double square_m, double marker_m, const std::string& dictionary) {
  const std::regex pattern(R"((checkerboard|charuco):(\d+)x(\d+))");
  std::smatch match;
  if (!std::regex_match(spec, match, pattern)) {
    throw InputError("--board '" + spec +
                     "': expected checkerboard:COLUMNSxROWS (inner corners, e.g. checkerboard:9x6) or "
                     "charuco:COLUMNSxROWS (squares, e.g. charuco:10x7)");
  }
  if (!(std::isfinite(square_m) && square_m > 0 && square_m < 1)) {
    throw InputError("--square-m must be a square's side in metres, more than 0 and less than 1");
  }
  const int columns = std::stoi(match[2]), rows = std::stoi(match[3]);
  BoardGeometry board;
  board.square_m = square_m;
  if (match[1] == "charuco") {
    // Fewer than three squares a side leave a single row of corners.
    if (columns < 3 || rows < 3 || columns > 100 || rows > 100) {
      throw InputError("--board '" + spec + "': a ChArUco board needs 3 to 100 squares a side");
    }
    if (!(std::isfinite(marker_m) && marker_m > 0 && marker_m < square_m)) {
      throw InputError("--marker-m must be a ChArUco marker's side in metres, more than 0 and less than --square-m");
    }
    if (!isArucoDictionary(dictionary)) {
      throw InputError("--dictionary '" + dictionary + "': expected one of OpenCV's predefined ArUco dictionaries (" +
                       arucoDictionaryNames() + ")");
    }
    board.kind = BoardKind::kCharuco;
    board.inner_columns = columns - 1;
    board.inner_rows = rows - 1;
    board.marker_m = marker_m;
    board.dictionary = dictionary;
    // A marker in every other square, each a different one.
    if (columns * rows / 2 > arucoDictionarySize(dictionary)) {
      throw InputError("--board '" + spec + "': " + dictionary + " holds " +
                       std::to_string(arucoDictionarySize(dictionary)) + " markers, too few for " +
                       std::to_string(columns * rows / 2) + " white squares");
    }
    return board;
  }
  board.inner_columns = columns;
  board.inner_rows = rows;
  // Fewer than three corners a side leave the detector nothing to order.
  if (columns < 3 || rows < 3 || columns > 100 || rows > 100) {
    throw InputError("--board '" + spec + "': a checkerboard needs 3 to 100 inner corners a side");
  }
  // A board with both counts even or both odd looks the same turned half
  // round, and the detector may number its corners from either end: the
  // detection numbers such boards alike (numberHalfTurnedBoardsAlike). A
  // square one looks the same turned a quarter round too, which nothing
  // in its views can resolve.
  if (columns == rows) {
    throw InputError("--board '" + spec + "': a square board looks the same turned a quarter round; use one with "
                     "two different counts (e.g. 9x6 or 8x6)");
  }
  return board;
}

}  // namespace hullmap
