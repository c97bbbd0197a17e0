// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

namespace hullmap {

// How far the view moved between two frames as one shift of the image,
// by phase correlation (Kuglin and Hines 1975) of their equalised
// luminance at half size, band-passed (a difference of Gaussians of 1 and
// 6 px there) so that the lamps' cone, which moves with the camera, does
// not pull the peak to no shift. A guess for where to look, for frames
// whose landmarks the descriptors alone cannot pair: on the demo dive the
// jump to the next transect (287 px down) comes out within 15 px.
// Nothing where the peak is too weak to trust.
struct ImageShiftOptions {
  double min_response = 0.05;  // the normalised correlation peak, 0 to 1
};

std::optional<Eigen::Vector2d> imageShift(const cv::Mat1f& earlier, const cv::Mat1f& later,
                                          const ImageShiftOptions& options = {});

}  // namespace hullmap
