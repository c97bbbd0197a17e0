// SPDX-License-Identifier: GPL-3.0-or-later
#include "depth_errors.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace hullmap::cli {

using nlohmann::json;

DepthErrors::Region DepthErrors::regionOf(int u, int v) const {
  const bool near_side = u < width_ / 5 || u >= width_ - width_ / 5;
  const bool near_top = v < height_ / 5 || v >= height_ - height_ / 5;
  if (near_side && near_top) return kCorners;
  return near_side || near_top ? kEdges : kCentre;
}

void DepthErrors::add(const cv::Mat1f& estimate, const cv::Mat1f& truth, const cv::Mat1b* covisible) {
  if (estimate.size() != truth.size()) {
    throw InputError("a depth map of " + std::to_string(estimate.cols) + " x " + std::to_string(estimate.rows) +
                     " px against ground truth of " + std::to_string(truth.cols) + " x " + std::to_string(truth.rows));
  }
  if (covisible && covisible->size() != truth.size()) throw InputError("a covisible mask of another size than its depth map");
  const int columns = (truth.cols + kCellPx - 1) / kCellPx;
  if (width_ == 0) {
    width_ = truth.cols;
    height_ = truth.rows;
    cell_sum_.assign(static_cast<size_t>(columns * ((height_ + kCellPx - 1) / kCellPx)), 0);
    cell_count_.assign(cell_sum_.size(), 0);
  } else if (truth.cols != width_ || truth.rows != height_) {
    throw InputError("depth maps of " + std::to_string(truth.cols) + " x " + std::to_string(truth.rows) +
                     " px after ones of " + std::to_string(width_) + " x " + std::to_string(height_));
  }
  ++frames_;
  if (covisible) ++frames_with_covisibility_;
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      const float t = truth(v, u);
      if (!(t > 0) || !std::isfinite(t)) continue;
      Errors& region = regions_[regionOf(u, v)];
      const float e = estimate(v, u);
      const bool estimated = e > 0 && std::isfinite(e);
      const bool seen_by_both = covisible && (*covisible)(v, u) != 0;
      for (Errors* errors : {&all_, &region}) {
        ++errors->with_truth;
        errors->covisible += seen_by_both;
        errors->covisible_estimated += seen_by_both && estimated;
        errors->estimated_not_covisible += covisible && !seen_by_both && estimated;
      }
      if (!estimated) continue;
      const float error = std::abs(e - t);
      for (Errors* errors : {&all_, &region}) {
        errors->absolute_m.push_back(error);
        errors->relative.push_back(error / t);
      }
      const size_t cell = static_cast<size_t>((v / kCellPx) * columns + u / kCellPx);
      cell_sum_[cell] += error / t;
      ++cell_count_[cell];
    }
  }
}

json DepthErrors::Errors::summary(bool with_covisibility) const {
  std::vector<float> sorted = absolute_m;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (float e : sorted) sum += e;
  const long over_1 = std::count_if(relative.begin(), relative.end(), [](float r) { return r > 0.01f; });
  const long over_2 = std::count_if(relative.begin(), relative.end(), [](float r) { return r > 0.02f; });
  const long over_5 = std::count_if(relative.begin(), relative.end(), [](float r) { return r > 0.05f; });
  const double estimated = static_cast<double>(sorted.size());
  json report = {{"pixels_with_truth", with_truth},
                 {"completeness", with_truth > 0 ? estimated / with_truth : 0.0},
                 {"mean_abs_error_m", sorted.empty() ? NAN : sum / estimated},
                 {"median_abs_error_m", sorted.empty() ? NAN : sorted[sorted.size() / 2]},
                 {"fraction_over_1_percent", sorted.empty() ? NAN : over_1 / estimated},
                 {"fraction_over_2_percent", sorted.empty() ? NAN : over_2 / estimated},
                 {"fraction_over_5_percent", sorted.empty() ? NAN : over_5 / estimated}};
  if (with_covisibility) {
    report["pixels_covisible"] = covisible;
    report["completeness_covisible"] = covisible > 0 ? static_cast<double>(covisible_estimated) / covisible : 0.0;
    report["estimated_not_covisible"] = estimated_not_covisible;
  }
  return report;
}

json DepthErrors::summary() const {
  // Covisible figures only over frames that all had a mask: a mix would
  // count some frames' pixels and not others'.
  const bool with_covisibility = frames_ > 0 && frames_with_covisibility_ == frames_;
  json report = all_.summary(with_covisibility);
  const char* const names[kRegions] = {"centre", "edges", "corners"};
  for (int r = 0; r < kRegions; ++r) report["regions"][names[r]] = regions_[r].summary(with_covisibility);
  return report;
}

ImageField DepthErrors::errorMap() const {
  ImageField field{(width_ + kCellPx - 1) / kCellPx, (height_ + kCellPx - 1) / kCellPx, kCellPx, {}};
  for (size_t c = 0; c < cell_sum_.size(); ++c) {
    field.values.push_back(cell_count_[c] ? static_cast<float>(100 * cell_sum_[c] / cell_count_[c]) : NAN);
  }
  return field;
}

}  // namespace hullmap::cli
