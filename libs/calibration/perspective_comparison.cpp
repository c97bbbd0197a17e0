// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/perspective_comparison.h"

#include "calibration/air_calibration.h"

namespace hullmap {

PerspectiveFit fitPerspectiveToViews(const std::vector<BoardView>& views, const CheckerboardGeometry& board) {
  const LensCalibration calibration = calibrateLensInAir(views, board, AirCalibrationOptions{});
  PerspectiveFit fit{calibration.lens, calibration.rms_px, {}};
  const std::vector<Eigen::Vector3d> corners = checkerboardCorners(board);
  for (size_t k = 0; k < views.size(); ++k) {
    if (calibration.residuals[k].outlier) continue;
    for (size_t c = 0; c < corners.size(); ++c) {
      const std::optional<Eigen::Vector2d> pixel =
          calibration.lens.projectDirection(calibration.camera_from_board[k] * corners[c]);
      if (pixel) fit.residuals.push_back({views[k].corners[c], (*pixel - views[k].corners[c]).norm()});
    }
  }
  return fit;
}

}  // namespace hullmap
