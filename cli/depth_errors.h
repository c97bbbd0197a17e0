// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <vector>

#include "heat_map.h"

namespace hullmap::cli {

// Estimated depth maps against ground truth, frame after frame: over all
// pixels and per region of the image, the parts a wide-angle port treats
// differently: the corners (within a fifth of the width and of the height
// of a corner), the edges (within a fifth of one side, not a corner) and
// the centre.
class DepthErrors {
 public:
  // Both float32 of one size, metres; 0 or NaN where invalid. `covisible`
  // (optional, the same size): the pixels whose true surface point the
  // other camera sees too (stereo/covisibility.h). Throws InputError for
  // another size than the first frame's.
  void add(const cv::Mat1f& estimate, const cv::Mat1f& truth, const cv::Mat1b* covisible = nullptr);

  // The completeness (pixels with a true depth that have an estimate), the
  // mean and median absolute error, the fractions of estimated pixels off
  // by more than 1 %, 2 % and 5 % of the depth; where every frame came
  // with a covisible mask, the completeness over the covisible pixels and
  // the estimates outside them (pixels the other camera cannot see, so any
  // depth there is a guess); "regions" holds the same per region.
  nlohmann::json summary() const;
  // The mean relative error (%) per cell of `kCellPx`, over every frame.
  ImageField errorMap() const;

  static constexpr int kCellPx = 16;

 private:
  enum Region { kCentre, kEdges, kCorners, kRegions };
  struct Errors {
    std::vector<float> absolute_m, relative;
    long with_truth = 0;
    long covisible = 0, covisible_estimated = 0, estimated_not_covisible = 0;
    nlohmann::json summary(bool with_covisibility) const;
  };
  Region regionOf(int u, int v) const;

  int width_ = 0, height_ = 0;
  long frames_ = 0, frames_with_covisibility_ = 0;
  Errors all_, regions_[kRegions];
  std::vector<double> cell_sum_;
  std::vector<long> cell_count_;
};

}  // namespace hullmap::cli
