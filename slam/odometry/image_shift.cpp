// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/image_shift.h"

#include <cmath>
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

cv::Mat1f zoomed(const cv::Mat1f& image, double zoom, const cv::Point2d& centre) {
  const cv::Matx23d about_centre(zoom, 0, (1 - zoom) * centre.x, 0, zoom, (1 - zoom) * centre.y);
  cv::Mat1f result;
  cv::warpAffine(image, result, about_centre, image.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return result;
}

}  // namespace

std::optional<ImageShift> imageShift(const cv::Mat1f& earlier, const cv::Mat1f& later,
                                     const ImageShiftOptions& options) {
  if (earlier.empty() || earlier.size() != later.size()) return std::nullopt;
  const cv::Mat1f a = bandPassed(earlier), b = bandPassed(later);
  cv::Mat window;
  cv::createHanningWindow(window, a.size(), CV_32F);
  // Half-size pixel centres: the full-size centre (w - 1) / 2 at half size.
  const cv::Point2d centre(0.5 * (a.cols - 1), 0.5 * (a.rows - 1));
  const int rungs = static_cast<int>(std::floor(std::log(options.max_zoom) / std::log(options.zoom_step) + 1e-9));
  double best_response = 0;
  std::optional<ImageShift> best;
  for (int rung = -rungs; rung <= rungs; ++rung) {
    const double zoom = std::pow(options.zoom_step, rung);
    double response = 0;
    const cv::Point2d shift = cv::phaseCorrelate(rung == 0 ? a : zoomed(a, zoom, centre), b, window, &response);
    if (!(response > best_response)) continue;
    best_response = response;
    best = ImageShift{zoom, Eigen::Vector2d(0.5 * (earlier.cols - 1), 0.5 * (earlier.rows - 1)),
                      Eigen::Vector2d(2 * shift.x, 2 * shift.y)};
  }
  if (!(best_response >= options.min_response)) return std::nullopt;
  return best;
}

}  // namespace hullmap
