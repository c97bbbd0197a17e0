// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/image_similarity.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace hullmap {
namespace {

constexpr int kWindow = 11;
constexpr double kSigma = 1.5;
constexpr double kC1 = (0.01 * 255) * (0.01 * 255), kC2 = (0.03 * 255) * (0.03 * 255);

cv::Mat1d gaussian(const cv::Mat1d& image) {
  cv::Mat1d blurred;
  cv::GaussianBlur(image, blurred, cv::Size(kWindow, kWindow), kSigma, kSigma, cv::BORDER_REPLICATE);
  return blurred;
}

}  // namespace

void ImageSimilarity::add(const cv::Mat3b& rendered, const cv::Mat3b& reference, const cv::Mat1b& mask) {
  for (int v = 0; v < mask.rows; ++v) {
    for (int u = 0; u < mask.cols; ++u) {
      if (!mask(v, u)) continue;
      ++pixels_;
      for (int c = 0; c < 3; ++c) {
        const double difference = static_cast<double>(rendered(v, u)[c]) - reference(v, u)[c];
        squared_error_ += difference * difference;
      }
    }
  }
  cv::Mat1b window_inside;
  cv::erode(mask, window_inside, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(kWindow, kWindow)),
            cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  if (cv::countNonZero(window_inside) == 0) return;
  cv::Mat channels_x[3], channels_y[3];
  cv::split(rendered, channels_x);
  cv::split(reference, channels_y);
  for (int c = 0; c < 3; ++c) {
    cv::Mat1d x, y;
    channels_x[c].convertTo(x, CV_64F);
    channels_y[c].convertTo(y, CV_64F);
    const cv::Mat1d mean_x = gaussian(x), mean_y = gaussian(y);
    const cv::Mat1d xx = gaussian(x.mul(x)), yy = gaussian(y.mul(y)), xy = gaussian(x.mul(y));
    for (int v = 0; v < mask.rows; ++v) {
      for (int u = 0; u < mask.cols; ++u) {
        if (!window_inside(v, u)) continue;
        const double mx = mean_x(v, u), my = mean_y(v, u);
        const double vx = xx(v, u) - mx * mx, vy = yy(v, u) - my * my, cxy = xy(v, u) - mx * my;
        ssim_sum_ += (2 * mx * my + kC1) * (2 * cxy + kC2) / ((mx * mx + my * my + kC1) * (vx + vy + kC2));
        ++ssim_samples_;
      }
    }
  }
}

double ImageSimilarity::psnrDb() const {
  if (pixels_ == 0) return NAN;
  const double mean_squared_error = squared_error_ / (3.0 * pixels_);
  return 10 * std::log10(255.0 * 255.0 / mean_squared_error);
}

double ImageSimilarity::ssim() const { return ssim_samples_ ? ssim_sum_ / ssim_samples_ : NAN; }

}  // namespace hullmap
