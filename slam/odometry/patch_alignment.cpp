// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/patch_alignment.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

namespace hullmap {
namespace {

// Bilinear value and gradient of `image` at (x, y); false outside.
bool sample(const cv::Mat1f& image, double x, double y, float* value, float* dx, float* dy) {
  if (!(x >= 0 && y >= 0 && x < image.cols - 1 && y < image.rows - 1)) return false;
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float a = image(y0, x0), b = image(y0, x0 + 1), c = image(y0 + 1, x0), d = image(y0 + 1, x0 + 1);
  const float upper = a + fx * (b - a), lower = c + fx * (d - c);
  *value = upper + fy * (lower - upper);
  if (dx) *dx = (b - a) + fy * ((d - c) - (b - a));
  if (dy) *dy = lower - upper;
  return true;
}

}  // namespace

std::optional<Eigen::Vector2d> alignPatch(const cv::Mat1f& from, const Eigen::Vector2d& at, const cv::Mat1f& to,
                                          const Eigen::Vector2d& guess, const PatchAlignmentOptions& options) {
  const int r = options.radius_px, side = 2 * r + 1;
  std::vector<float> reference(static_cast<size_t>(side) * side);
  double mean = 0;
  for (int j = -r, k = 0; j <= r; ++j) {
    for (int i = -r; i <= r; ++i, ++k) {
      if (!sample(from, at.x() + i, at.y() + j, &reference[k], nullptr, nullptr)) return std::nullopt;
      mean += reference[k];
    }
  }
  mean /= static_cast<double>(reference.size());
  // Unknowns: the shift (x, y), a gain and an offset, with the window's
  // values entering as gain * value + offset against the reference.
  Eigen::Vector2d position = guess;
  double gain = 1, offset = 0;
  bool settled = false;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    Eigen::Matrix4d normal = Eigen::Matrix4d::Zero();
    Eigen::Vector4d gradient = Eigen::Vector4d::Zero();
    for (int j = -r, k = 0; j <= r; ++j) {
      for (int i = -r; i <= r; ++i, ++k) {
        float value, dx, dy;
        if (!sample(to, position.x() + i, position.y() + j, &value, &dx, &dy)) return std::nullopt;
        const double centred = value - mean;
        const double residual = gain * centred + offset - (reference[k] - mean);
        const Eigen::Vector4d jacobian(gain * dx, gain * dy, centred, 1);
        normal += jacobian * jacobian.transpose();
        gradient += jacobian * residual;
      }
    }
    const Eigen::LDLT<Eigen::Matrix4d> solver(normal);
    if (solver.info() != Eigen::Success) return std::nullopt;
    const Eigen::Vector4d step = -solver.solve(gradient);
    if (!step.allFinite()) return std::nullopt;
    position += step.head<2>();
    gain += step(2);
    offset += step(3);
    if ((position - guess).norm() > options.max_shift_px) return std::nullopt;
    if (step.head<2>().norm() < 0.005) {
      settled = true;
      break;
    }
  }
  if (!settled || !(gain > 0.5 && gain < 2)) return std::nullopt;
  // The windows' correlation where the alignment settled.
  double sum_ab = 0, sum_aa = 0, sum_bb = 0, sum_b = 0;
  std::vector<float> found(reference.size());
  for (int j = -r, k = 0; j <= r; ++j) {
    for (int i = -r; i <= r; ++i, ++k) {
      if (!sample(to, position.x() + i, position.y() + j, &found[k], nullptr, nullptr)) return std::nullopt;
      sum_b += found[k];
    }
  }
  const double found_mean = sum_b / static_cast<double>(found.size());
  for (size_t k = 0; k < found.size(); ++k) {
    const double a = reference[k] - mean, b = found[k] - found_mean;
    sum_ab += a * b;
    sum_aa += a * a;
    sum_bb += b * b;
  }
  if (!(sum_aa > 0 && sum_bb > 0) || sum_ab / std::sqrt(sum_aa * sum_bb) < options.min_correlation) return std::nullopt;
  return position;
}

}  // namespace hullmap
