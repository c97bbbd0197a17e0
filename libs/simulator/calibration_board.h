// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "calibration/checkerboard.h"
#include "simulator/scene.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// The board at `world_from_board`: the squares black and white, the one
// left of and above corner (0, 0) white, which makes
// cv::findChessboardCornersSB number the corners as checkerboardCorners
// does (cv::findChessboardCorners numbers these boards from the other end:
// reverse its list). A white margin one square wide frames the squares so
// that the outer ones have edges a detector can find; nothing lies beyond.
// Both faces show the pattern: the poses below only ever show the -z face.
class CheckerboardScene : public Scene {
 public:
  static constexpr float kBlackAlbedo = 0.05f;
  static constexpr float kWhiteAlbedo = 0.85f;

  CheckerboardScene(const CheckerboardGeometry& board, const RigidTransform& world_from_board);
  std::optional<SurfaceSample> intersect(const Eigen::Vector3d& origin,
                                         const Eigen::Vector3d& direction) const override;

 private:
  CheckerboardGeometry board_;
  RigidTransform world_from_board_;
  RigidTransform board_from_world_;
};

// `count` left_camera_from_board poses as a calibration session would take
// them: the pattern's centre 0.4 to 1.6 m in front (camera z), the board
// tilted up to 45 degrees from facing the camera and turned up to 15
// degrees in its plane, held roughly upright; placed near the four image
// corners in turn, where a wide-angle lens and its port distort most and a
// calibration needs corners most, and every fifth pose anywhere. Every
// inner corner projects (green) into both images at least kBoardMarginPx
// from the border, so that a detector's window never leaves the image, and
// the whole board, margin included, lies inside both; drawings that fail
// are drawn again (under water the magnified board fits near a corner
// only when far, so those poses lean to the far end). Deterministic for a
// seed. Throws RuntimeFailure if the rig cannot see the board whole at all.
inline constexpr double kBoardMarginPx = 15;
std::vector<RigidTransform> drawBoardPoses(const CheckerboardGeometry& board, const StereoRig& rig, int count,
                                           std::uint64_t seed);

}  // namespace hullmap
