// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/board_detection.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hullmap {
namespace {

BoardGeometry checkerboard(int inner_columns, int inner_rows) {
  BoardGeometry board;
  board.inner_columns = inner_columns;
  board.inner_rows = inner_rows;
  return board;
}

// A view of the board's inner corners as a detector numbers them, its
// first row turned `angle_deg` from the image's x axis (y down), about the
// image centre; `half_turned`: numbered from the other end.
BoardView viewAt(const BoardGeometry& board, double angle_deg, bool half_turned) {
  const double angle = angle_deg * M_PI / 180;
  const Eigen::Vector2d along(std::cos(angle), std::sin(angle)), across(-std::sin(angle), std::cos(angle));
  BoardView view;
  view.size = {1024, 768};
  for (int j = 0; j < board.inner_rows; ++j) {
    for (int i = 0; i < board.inner_columns; ++i) {
      const double u = (i - 0.5 * (board.inner_columns - 1)) * 30, v = (j - 0.5 * (board.inner_rows - 1)) * 30;
      view.corners.push_back(Eigen::Vector2d(512, 384) + u * along + v * across);
      view.ids.push_back(j * board.inner_columns + i);
    }
  }
  if (half_turned) std::reverse(view.corners.begin(), view.corners.end());
  return view;
}

TEST(BoardDetection, NumbersBoardsThatLookAlikeHalfTurnedAllTheSameWay) {
  const BoardGeometry board = checkerboard(8, 6);
  ASSERT_TRUE(board.looksAlikeTurnedHalfRound());
  // Upright and tilted views, some numbered from the other end; a run of
  // views whose rows stand near the vertical (80, 95, 100 degrees), where
  // each follows the one before; one missing view.
  const std::vector<std::pair<double, bool>> seen = {{0, false},  {20, true},  {-40, false}, {55, true},
                                                     {80, false}, {95, true},  {100, false}, {170, false},
                                                     {-10, true}};
  std::vector<std::optional<BoardView>> views;
  for (const auto& [angle, turned] : seen) views.push_back(viewAt(board, angle, turned));
  views.insert(views.begin() + 3, std::nullopt);
  numberHalfTurnedBoardsAlike(views, board);
  const std::vector<double> expected_row_angle_deg = {0, 20, -40, 55, 80, 95, 100, -10, -10};
  size_t k = 0;
  for (const std::optional<BoardView>& view : views) {
    if (!view) continue;
    const Eigen::Vector2d row = view->corners[board.inner_columns - 1] - view->corners[0];
    // The row as numbered now, against the row of the board as it lies (or turned half round, for 170 degrees).
    const double expected = expected_row_angle_deg[k] * M_PI / 180;
    EXPECT_GT(row.normalized().dot(Eigen::Vector2d(std::cos(expected), std::sin(expected))), 0.99) << "view " << k;
    ++k;
  }
  EXPECT_EQ(k, seen.size());
}

TEST(BoardDetection, LeavesBoardsWhoseEndsDifferAsFound) {
  const BoardGeometry board = checkerboard(9, 6);
  ASSERT_FALSE(board.looksAlikeTurnedHalfRound());
  std::vector<std::optional<BoardView>> views = {viewAt(board, 0, true)};
  const std::vector<Eigen::Vector2d> before = views[0]->corners;
  numberHalfTurnedBoardsAlike(views, board);
  EXPECT_EQ(views[0]->corners, before);
}

}  // namespace
}  // namespace hullmap
