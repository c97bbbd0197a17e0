// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/checkerboard.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace hullmap {
namespace {

TEST(Checkerboard, NumbersCornersRowByRowAsOpenCvDoes) {
  const std::vector<Eigen::Vector3d> corners = checkerboardCorners({9, 6, 0.025});
  ASSERT_EQ(corners.size(), 54u);
  EXPECT_TRUE(corners[1].isApprox(Eigen::Vector3d(0.025, 0, 0)));
  EXPECT_TRUE(corners[9].isApprox(Eigen::Vector3d(0, 0.025, 0)));
  EXPECT_TRUE(corners[53].isApprox(Eigen::Vector3d(0.2, 0.125, 0)));
}

TEST(Checkerboard, ParsesBoardSpecsAndNamesWhatIsWrong) {
  const CheckerboardGeometry board = parseBoardSpec("checkerboard:9x6", 0.025);
  EXPECT_EQ(board.inner_columns, 9);
  EXPECT_EQ(board.inner_rows, 6);
  EXPECT_DOUBLE_EQ(board.square_m, 0.025);
  for (const char* bad : {"chessboard:9x6", "checkerboard:9", "checkerboard:2x6", "checkerboard:7x7", "checkerboard:8x6"}) {
    EXPECT_THROW(parseBoardSpec(bad, 0.025), InputError) << bad;
  }
  EXPECT_THROW(parseBoardSpec("checkerboard:9x6", 0), InputError);
  EXPECT_THROW(parseBoardSpec("checkerboard:9x6", NAN), InputError);
}

}  // namespace
}  // namespace hullmap
