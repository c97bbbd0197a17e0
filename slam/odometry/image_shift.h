// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

namespace hullmap {

// How the view moved between two frames as one zoom about the image's
// centre and one shift, by phase correlation (Kuglin and Hines 1975) of
// two images of one channel at half size, band-passed (a difference of
// Gaussians of 1 and 6 px there) so that the lamps' cone, which moves with
// the camera, does not pull the peak to no shift; the earlier image is
// zoomed by each of a ladder of factors first, and the zoom whose
// correlation peaks highest is kept (the hull came nearer or fell away
// between the frames). A guess for where to look, for frames whose
// landmarks the descriptors alone cannot pair: on the demo dive the jump
// to the next transect (287 px down) comes out within 15 px. Nothing where
// the peak is too weak to trust.
struct ImageShiftOptions {
  double min_response = 0.05;  // the normalised correlation peak, 0 to 1
  double zoom_step = 1.1;      // between the rungs of the ladder
  double max_zoom = 1.5;       // either way
};

struct ImageShift {
  double zoom = 1;         // how much larger the later image shows things
  Eigen::Vector2d centre;  // of the zoom, px
  Eigen::Vector2d shift;   // px
  // Where an earlier pixel lies in the later image.
  Eigen::Vector2d operator()(const Eigen::Vector2d& earlier_pixel) const {
    return centre + zoom * (earlier_pixel - centre) + shift;
  }
};

std::optional<ImageShift> imageShift(const cv::Mat1f& earlier, const cv::Mat1f& later,
                                     const ImageShiftOptions& options = {});

}  // namespace hullmap
