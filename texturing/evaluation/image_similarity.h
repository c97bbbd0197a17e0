// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <opencv2/core.hpp>

namespace hullmap {

// How alike a rendering is to the image it stands for, summed over many
// image pairs (pooled: every compared pixel counts once, whichever image
// it is in).
class ImageSimilarity {
 public:
  // Adds the pixels where `mask` is set. PSNR counts each such pixel's
  // three channels; SSIM (Wang et al. 2004: 11 x 11 Gaussian window of
  // sigma 1.5, K1 0.01, K2 0.03, L 255) each channel of the pixels whose
  // whole window lies inside the mask, so that no uncompared pixel enters.
  void add(const cv::Mat3b& rendered, const cv::Mat3b& reference, const cv::Mat1b& mask);

  long pixels() const { return pixels_; }
  double psnrDb() const;  // 10 log10(255^2 / mean squared error); NaN before any pixel
  double ssim() const;    // the mean over channels and window centres; NaN before any

 private:
  long pixels_ = 0, ssim_samples_ = 0;
  double squared_error_ = 0, ssim_sum_ = 0;
};

}  // namespace hullmap
