// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/subpixel_refinement.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace hullmap {
namespace {

// How the disparity changes across a window: the slopes of the plane
// fitted by least squares to the matcher's disparities round a pixel.
// Fitted over the refinement's own window the slopes are noisy: on the
// demo dive the median depth error was 1.62 mm with slopes from the
// 9 x 9 px window, 1.56 mm from 17 x 17, 1.51 from 25 x 25 and 1.48 from
// 41 x 41 (the matcher alone: 1.72). So the fit spans a larger box,
// summed from integral images in constant time whatever its size.
class DisparitySlopes {
 public:
  DisparitySlopes(const cv::Mat1f& disparity, int radius) : radius_(radius) {
    // One term's image at a time (6 MB of doubles at 1024 x 768); the
    // nine integral images, 57 MB, live while a pair is refined.
    cv::Mat1d term(disparity.size());
    for (int t = 0; t < kTerms; ++t) {
      for (int y = 0; y < disparity.rows; ++y) {
        for (int x = 0; x < disparity.cols; ++x) {
          const double d = disparity(y, x);
          term(y, x) = std::isfinite(d) ? termOf(t, x, y, d) : 0.0;
        }
      }
      cv::integral(term, sums_[t], CV_64F);
    }
  }

  Eigen::Vector2f at(int x, int y) const {
    const int x0 = std::max(x - radius_, 0), y0 = std::max(y - radius_, 0);
    const int x1 = std::min(x + radius_ + 1, sums_[0].cols - 1), y1 = std::min(y + radius_ + 1, sums_[0].rows - 1);
    double s[kTerms];
    for (int t = 0; t < kTerms; ++t) {
      const cv::Mat1d& sum = sums_[t];
      s[t] = sum(y1, x1) - sum(y0, x1) - sum(y1, x0) + sum(y0, x0);
    }
    const double n = s[0];
    // Too few matches to tell a slope from noise: a fronto-parallel window.
    if (n < 0.25 * (x1 - x0) * (y1 - y0)) return Eigen::Vector2f::Zero();
    // The sums about (x, y): i = X - x, j = Y - y.
    const double si = s[1] - n * x, sj = s[2] - n * y;
    const double sii = s[3] - 2.0 * x * s[1] + n * x * x, sjj = s[4] - 2.0 * y * s[2] + n * y * y;
    const double sij = s[5] - x * s[2] - y * s[1] + n * x * y;
    const double sid = s[7] - x * s[6], sjd = s[8] - y * s[6];
    Eigen::Matrix3d normal;
    normal << n, si, sj, si, sii, sij, sj, sij, sjj;
    const Eigen::LDLT<Eigen::Matrix3d> solver(normal);
    if (solver.info() != Eigen::Success) return Eigen::Vector2f::Zero();
    const Eigen::Vector3d plane = solver.solve(Eigen::Vector3d(s[6], sid, sjd));
    // A hull's disparity changes by a fraction of a pixel per pixel;
    // steeper fits come from a depth edge inside the box.
    if (!(plane.tail<2>().cwiseAbs().maxCoeff() < 0.5)) return Eigen::Vector2f::Zero();
    return plane.tail<2>().cast<float>();
  }

 private:
  static constexpr int kTerms = 9;  // 1, x, y, x^2, y^2, x y, d, x d, y d
  static double termOf(int t, double x, double y, double d) {
    switch (t) {
      case 0: return 1;
      case 1: return x;
      case 2: return y;
      case 3: return x * x;
      case 4: return y * y;
      case 5: return x * y;
      case 6: return d;
      case 7: return x * d;
      default: return y * d;
    }
  }
  int radius_;
  cv::Mat1d sums_[kTerms];
};

struct Refiner {
  const cv::Mat1f& left;
  const cv::Mat1f& right;
  const EpipolarCurves* curves;
  const SubpixelRefinementOptions& options;

  // The refined disparity at left pixel (x, y), or nullopt where the
  // alignment failed.
  std::optional<float> refine(int x, int y, float start, const Eigen::Vector2f& slope) const {
    const int r = options.window_radius_px;
    if (x - r < 0 || y - r < 0 || x + r >= left.cols || y + r >= left.rows) return std::nullopt;
    // The right image's values enter as gain * (R - kMid) + offset: about
    // the middle grey the gain and the offset are nearly independent, and
    // the float normal equations stay well conditioned.
    constexpr float kMid = 128;
    float disparity = start, gain = 1, offset = kMid;
    for (int iteration = 0; iteration < options.iterations; ++iteration) {
      // The partner's row offset and how it changes with the disparity,
      // at the centre: over a window the bend changes by far less than a
      // hundredth of a pixel.
      float bend = 0, bend_rate = 0;
      if (curves) {
        bend = static_cast<float>(curves->bend(x, y, disparity));
        bend_rate = static_cast<float>(curves->bend(x, y, disparity + 0.5) - curves->bend(x, y, disparity - 0.5));
      }
      // Every sample of a window row lies on the same pair of right-image
      // rows (the bend is the window's), between these columns:
      const float widest_shift = disparity + std::abs(slope.x()) * r + std::abs(slope.y()) * r;
      const float narrowest_shift = disparity - std::abs(slope.x()) * r - std::abs(slope.y()) * r;
      const float top = static_cast<float>(y - r) + bend;
      if (!(static_cast<float>(x - r) - widest_shift >= 0 && static_cast<float>(x + r) - narrowest_shift < right.cols - 1 &&
            top >= 0 && top + 2 * r < right.rows - 1)) {
        return std::nullopt;  // the window's partner leaves the right image
      }
      const int upper_row = static_cast<int>(std::floor(top));
      const float fy = top - static_cast<float>(upper_row);
      // The normal equations' sums, accumulated as scalars: the window's
      // loop is the refinement's whole cost.
      float hdd = 0, hdg = 0, hdo = 0, hgg = 0, hgo = 0, bd = 0, bg = 0, bo = 0;
      for (int j = -r; j <= r; ++j) {
        const float* left_row = left[y + j];
        const float* above = right[upper_row + j + r];
        const float* below = right[upper_row + j + r + 1];
        const float row_disparity = disparity + slope.y() * static_cast<float>(j);
        for (int i = -r; i <= r; ++i) {
          // Bilinear, with its derivatives along x and y from the same
          // four pixels.
          const float xr = static_cast<float>(x + i) - (row_disparity + slope.x() * static_cast<float>(i));
          // xr >= 0: truncation is the floor; the bound guards against the
          // check above rounding the other way by an ulp.
          const int x0 = std::min(static_cast<int>(xr), right.cols - 2);
          const float fx = xr - static_cast<float>(x0);
          const float a = above[x0], b = above[x0 + 1], c = below[x0], e = below[x0 + 1];
          const float upper_value = a + fx * (b - a), lower_value = c + fx * (e - c);
          const float value = upper_value + fy * (lower_value - upper_value);
          const float dx = (b - a) + fy * ((e - c) - (b - a));
          const float dy = lower_value - upper_value;
          const float centred = value - kMid;
          const float residual = gain * centred + offset - left_row[x + i];
          // d(residual) / d(disparity, gain, offset): moving the match to
          // a larger disparity moves it left and by bend_rate down.
          const float jd = gain * (bend_rate * dy - dx), jg = centred;
          hdd += jd * jd;
          hdg += jd * jg;
          hdo += jd;
          hgg += jg * jg;
          hgo += jg;
          bd += jd * residual;
          bg += jg * residual;
          bo += residual;
        }
      }
      const float hoo = static_cast<float>((2 * r + 1) * (2 * r + 1));
      Eigen::Matrix3f normal;
      normal << hdd, hdg, hdo, hdg, hgg, hgo, hdo, hgo, hoo;
      const Eigen::Vector3f gradient(bd, bg, bo);
      const Eigen::LDLT<Eigen::Matrix3f> solver(normal);
      if (solver.info() != Eigen::Success || !(solver.vectorD().minCoeff() > 0)) return std::nullopt;
      const Eigen::Vector3f step = -solver.solve(gradient);
      if (!step.allFinite()) return std::nullopt;
      disparity += step.x();
      gain += step.y();
      offset += step.z();
      if (!(std::abs(disparity - start) <= options.max_shift_px)) return std::nullopt;
      if (std::abs(step.x()) < 0.005f) break;  // a tenth of what the noise leaves
    }
    // The two cameras see one surface through like optics: a gain far
    // from one means the window matched something else.
    if (!(gain > 0.5f && gain < 2.0f)) return std::nullopt;
    return disparity;
  }
};

}  // namespace

void refineDisparities(const cv::Mat& left, const cv::Mat& right, const EpipolarCurves* curves,
                       const SubpixelRefinementOptions& options, DisparityMap& matches) {
  if (!options.enabled) return;
  const bool grey = left.type() == CV_8UC1 || left.type() == CV_16UC1;
  if (!grey || right.type() != left.type() || left.size() != right.size() || matches.disparity.size() != left.size()) {
    throw InputError(
        "sub-pixel refinement: two 8 or 16-bit grey images of one type and the disparity map's size are needed");
  }
  if (options.window_radius_px < 1 || options.slope_radius_px < 1 || options.iterations < 1 ||
      !(options.max_shift_px > 0)) {
    throw InputError("sub-pixel refinement: window and slope radii and iterations of at least 1, and a positive shift");
  }
  cv::Mat1f left_grey, right_grey;
  // In 8-bit grey levels whatever the depth: the alignment's middle grey
  // and its convergence test are in them.
  const double scale = left.depth() == CV_16U ? 1.0 / kFineGreyLevels : 1.0;
  left.convertTo(left_grey, CV_32F, scale);
  right.convertTo(right_grey, CV_32F, scale);
  const cv::Mat1f matched = matches.disparity.clone();  // the slopes come from the matcher's values alone
  const DisparitySlopes slopes(matched, options.slope_radius_px);
  const Refiner refiner{left_grey, right_grey, curves, options};
#pragma omp parallel for schedule(dynamic, 8)
  for (int y = 0; y < matched.rows; ++y) {
    for (int x = 0; x < matched.cols; ++x) {
      const float start = matched(y, x);
      if (!std::isfinite(start)) continue;
      if (const std::optional<float> refined = refiner.refine(x, y, start, slopes.at(x, y))) {
        matches.disparity(y, x) = *refined;
      }
    }
  }
}

}  // namespace hullmap
