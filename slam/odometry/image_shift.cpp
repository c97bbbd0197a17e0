// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/image_shift.h"

#include <opencv2/imgproc.hpp>

namespace hullmap {
namespace {

cv::Mat1f bandPassed(const cv::Mat1f& image) {
  cv::Mat1f half, fine, coarse;
  cv::resize(image, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::GaussianBlur(half, fine, cv::Size(0, 0), 1.0);
  cv::GaussianBlur(half, coarse, cv::Size(0, 0), 6.0);
  return fine - coarse;
}

}  // namespace

std::optional<Eigen::Vector2d> imageShift(const cv::Mat1f& earlier, const cv::Mat1f& later,
                                          const ImageShiftOptions& options) {
  if (earlier.empty() || earlier.size() != later.size()) return std::nullopt;
  const cv::Mat1f a = bandPassed(earlier), b = bandPassed(later);
  cv::Mat window;
  cv::createHanningWindow(window, a.size(), CV_32F);
  double response = 0;
  const cv::Point2d shift = cv::phaseCorrelate(a, b, window, &response);
  if (!(response >= options.min_response)) return std::nullopt;
  return Eigen::Vector2d(2 * shift.x, 2 * shift.y);
}

}  // namespace hullmap
