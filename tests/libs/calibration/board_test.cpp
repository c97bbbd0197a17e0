// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/board.h"

#include <gtest/gtest.h>

#include "calibration/board_face.h"
#include "calibration/opencv_conversion.h"
#include "core/error.h"

namespace hullmap {
namespace {

TEST(Checkerboard, NumbersCornersRowByRowAsOpenCvDoes) {
  const std::vector<Eigen::Vector3d> corners = boardCorners({9, 6, 0.025});
  ASSERT_EQ(corners.size(), 54u);
  EXPECT_TRUE(corners[1].isApprox(Eigen::Vector3d(0.025, 0, 0)));
  EXPECT_TRUE(corners[9].isApprox(Eigen::Vector3d(0, 0.025, 0)));
  EXPECT_TRUE(corners[53].isApprox(Eigen::Vector3d(0.2, 0.125, 0)));
}

TEST(Checkerboard, ParsesBoardSpecsAndNamesWhatIsWrong) {
  const BoardGeometry board = parseBoardSpec("checkerboard:9x6", 0.025);
  EXPECT_EQ(board.inner_columns, 9);
  EXPECT_EQ(board.inner_rows, 6);
  EXPECT_DOUBLE_EQ(board.square_m, 0.025);
  for (const char* bad : {"chessboard:9x6", "checkerboard:9", "checkerboard:2x6", "checkerboard:7x7", "checkerboard:8x8"}) {
    EXPECT_THROW(parseBoardSpec(bad, 0.025), InputError) << bad;
  }
  // Both counts even (or both odd): the detection numbers its views alike.
  EXPECT_TRUE(parseBoardSpec("checkerboard:8x6", 0.025).looksAlikeTurnedHalfRound());
  EXPECT_FALSE(parseBoardSpec("checkerboard:9x6", 0.025).looksAlikeTurnedHalfRound());
  EXPECT_THROW(parseBoardSpec("checkerboard:9x6", 0), InputError);
  EXPECT_THROW(parseBoardSpec("checkerboard:9x6", NAN), InputError);
}

TEST(Charuco, ParsesBoardSpecsInSquaresAndNamesWhatIsWrong) {
  const BoardGeometry board = parseBoardSpec("charuco:10x7", 0.05, 0.0375, "DICT_4X4_50");
  EXPECT_EQ(board.kind, BoardKind::kCharuco);
  EXPECT_EQ(board.inner_columns, 9);
  EXPECT_EQ(board.inner_rows, 6);
  EXPECT_EQ(board.cornerCount(), 54);
  EXPECT_EQ(boardSpec(board), "charuco:10x7");
  EXPECT_EQ(boardSpec(parseBoardSpec("checkerboard:9x6", 0.025)), "checkerboard:9x6");
  EXPECT_EQ(board.description(), "10 x 7 ChArUco board (DICT_4X4_50)");
  // A ChArUco board may have both counts even: its markers tell its ends apart.
  EXPECT_NO_THROW(parseBoardSpec("charuco:8x6", 0.05, 0.0375, "DICT_4X4_50"));
  EXPECT_THROW(parseBoardSpec("charuco:10x7", 0.05, 0, "DICT_4X4_50"), InputError);       // no marker size
  EXPECT_THROW(parseBoardSpec("charuco:10x7", 0.05, 0.05, "DICT_4X4_50"), InputError);    // marker fills the square
  EXPECT_THROW(parseBoardSpec("charuco:10x7", 0.05, 0.0375, ""), InputError);             // no dictionary
  EXPECT_THROW(parseBoardSpec("charuco:10x7", 0.05, 0.0375, "DICT_9X9_50"), InputError);  // no such dictionary
  EXPECT_THROW(parseBoardSpec("charuco:2x7", 0.05, 0.0375, "DICT_4X4_50"), InputError);
  // 12 x 10 squares hold 60 markers; DICT_4X4_50 has 50.
  EXPECT_THROW(parseBoardSpec("charuco:12x10", 0.05, 0.0375, "DICT_4X4_50"), InputError);
  try {
    parseBoardSpec("charuco:10x7", 0.05, 0.0375, "DICT_9X9_50");
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("DICT_4X4_50"), std::string::npos) << "lists the dictionaries";
  }
}

// The face as OpenCV prints the same board (CharucoBoard::draw, the board
// filling the image, y down): the same squares and markers pixel for
// pixel, bar the pixels cut by an edge.
TEST(BoardFace, ShowsAChArUcoBoardAsOpenCvDrawsIt) {
  const BoardGeometry board = parseBoardSpec("charuco:6x5", 0.05, 0.035, "DICT_5X5_100");
  constexpr int kPixelsPerSquare = 60;
  cv::Mat drawn;
  openCvCharucoBoard(board)->draw(cv::Size(6 * kPixelsPerSquare, 5 * kPixelsPerSquare), drawn, 0, 1);
  const BoardFace face(board);
  int differing = 0;
  for (int v = 0; v < drawn.rows; ++v) {
    for (int u = 0; u < drawn.cols; ++u) {
      // Pixel centres, in the board frame (OpenCV's starts a square before corner (0, 0)).
      const double x = (u + 0.5) * board.square_m / kPixelsPerSquare - board.square_m;
      const double y = (v + 0.5) * board.square_m / kPixelsPerSquare - board.square_m;
      ASSERT_TRUE(face.covers(x, y));
      differing += face.isWhite(x, y) != (drawn.at<unsigned char>(v, u) > 127);
    }
  }
  EXPECT_LT(differing, drawn.total() / 100) << differing << " of " << drawn.total() << " pixels differ";
  // The white margin one square wide, and nothing beyond it.
  EXPECT_TRUE(face.covers(-1.9 * board.square_m, 0));
  EXPECT_TRUE(face.isWhite(-1.5 * board.square_m, 0.5 * board.square_m));
  EXPECT_FALSE(face.covers(-2.1 * board.square_m, 0));
}

TEST(BoardFace, ShowsACheckerboardWhiteAboveAndLeftOfItsFirstCorner) {
  const BoardGeometry board;  // 9 x 6 inner corners
  const BoardFace face(board);
  const double s = board.square_m;
  EXPECT_TRUE(face.isWhite(-0.5 * s, -0.5 * s));
  EXPECT_FALSE(face.isWhite(0.5 * s, -0.5 * s));
  EXPECT_TRUE(face.isWhite(0.5 * s, 0.5 * s));
  EXPECT_TRUE(face.isWhite(-1.5 * s, 0.5 * s));  // the margin
  EXPECT_TRUE(face.covers((board.inner_columns + 0.9) * s, 0));  // the last corner is at inner_columns - 1
  EXPECT_FALSE(face.covers((board.inner_columns + 1.1) * s, 0));
}

}  // namespace
}  // namespace hullmap
