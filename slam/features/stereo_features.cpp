// SPDX-License-Identifier: GPL-3.0-or-later
#include "features/stereo_features.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "core/error.h"
#include "stereo/triangulation.h"

namespace hullmap {
namespace {

using Side = PseudoRectification::Side;

// The strongest `per_cell` corners of each cell, strongest first within it.
std::vector<cv::KeyPoint> strongestPerCell(std::vector<cv::KeyPoint> corners, int cell_px, int per_cell) {
  std::stable_sort(corners.begin(), corners.end(),
                   [](const cv::KeyPoint& a, const cv::KeyPoint& b) { return a.response > b.response; });
  std::map<std::pair<int, int>, int> taken;
  std::vector<cv::KeyPoint> kept;
  for (const cv::KeyPoint& corner : corners) {
    const std::pair<int, int> cell{static_cast<int>(corner.pt.x) / cell_px, static_cast<int>(corner.pt.y) / cell_px};
    if (taken[cell]++ < per_cell) kept.push_back(corner);
  }
  return kept;
}

// A window of (2 r + 1)^2 values of a float image sampled bilinearly about
// a centre, or nothing where it leaves the image.
bool sampleWindow(const cv::Mat1f& image, double x, double y, int r, float* values) {
  const double left = x - r, top = y - r;
  if (!(left >= 0 && top >= 0 && x + r < image.cols - 1 && y + r < image.rows - 1)) return false;
  const int x0 = static_cast<int>(left), y0 = static_cast<int>(top);
  // The window's offsets are whole pixels: one pair of weights for all.
  const float fx = static_cast<float>(left - x0), fy = static_cast<float>(top - y0);
  const int side = 2 * r + 1;
  for (int j = 0; j < side; ++j) {
    const float* upper = image[y0 + j] + x0;
    const float* lower = image[y0 + j + 1] + x0;
    for (int i = 0; i < side; ++i) {
      const float top_value = upper[i] + fx * (upper[i + 1] - upper[i]);
      const float bottom_value = lower[i] + fx * (lower[i + 1] - lower[i]);
      *values++ = top_value + fy * (bottom_value - top_value);
    }
  }
  return true;
}

// The window's values made zero-mean and unit-norm; false where it is flat.
bool normalise(float* values, int count) {
  double sum = 0, squares = 0;
  for (int k = 0; k < count; ++k) sum += values[k];
  const float mean = static_cast<float>(sum / count);
  for (int k = 0; k < count; ++k) {
    values[k] -= mean;
    squares += static_cast<double>(values[k]) * values[k];
  }
  if (!(squares > 1e-6 * count)) return false;
  const float scale = static_cast<float>(1 / std::sqrt(squares));
  for (int k = 0; k < count; ++k) values[k] *= scale;
  return true;
}

// The right pseudo-rectified position of a left one's partner: the
// disparity whose window correlates best along the curve, to a fraction
// of a disparity (a parabola through the scores round the best).
std::optional<Eigen::Vector2d> partnerAlongCurve(const Eigen::Vector2d& left, const cv::Mat1f& left_image,
                                                 const cv::Mat1f& right_image, const EpipolarCurves& curves,
                                                 const StereoFeatureOptions& options,
                                                 const std::optional<DepthBand>& band) {
  const int r = options.window_radius_px, count = (2 * r + 1) * (2 * r + 1);
  std::vector<float> reference(count), candidate(count);
  if (!sampleWindow(left_image, left.x(), left.y(), r, reference.data()) || !normalise(reference.data(), count)) {
    return std::nullopt;
  }
  auto [farthest, nearest] = curves.disparityRange(left.x(), left.y());
  if (!std::isfinite(farthest) || !std::isfinite(nearest)) return std::nullopt;
  if (band) {
    const std::optional<Eigen::Vector2d> far = curves.exactRightPixel(left, band->farthest_m);
    const std::optional<Eigen::Vector2d> near = curves.exactRightPixel(left, band->nearest_m);
    if (far) farthest = std::max(farthest, left.x() - far->x());
    if (near) nearest = std::min(nearest, left.x() - near->x());
    if (!(nearest > farthest)) return std::nullopt;
  }
  const int first = static_cast<int>(std::floor(farthest)) - 1, last = static_cast<int>(std::ceil(nearest)) + 1;
  std::vector<float> scores(static_cast<size_t>(last - first + 1), -2.0f);
  auto rightAt = [&](double disparity) {
    return Eigen::Vector2d(left.x() - disparity, left.y() + curves.bend(left.x(), left.y(), disparity));
  };
  int best = -1;
  for (int d = first; d <= last; ++d) {
    const Eigen::Vector2d at = rightAt(d);
    if (!sampleWindow(right_image, at.x(), at.y(), r, candidate.data()) || !normalise(candidate.data(), count)) {
      continue;
    }
    float score = 0;
    for (int k = 0; k < count; ++k) score += reference[k] * candidate[k];
    scores[static_cast<size_t>(d - first)] = score;
    if (best < 0 || score > scores[static_cast<size_t>(best - first)]) best = d;
  }
  if (best <= first || best >= last) return std::nullopt;  // none, or at an end of the range
  const float top = scores[static_cast<size_t>(best - first)];
  if (top < options.min_correlation) return std::nullopt;
  float rival = -2;
  for (int d = first; d <= last; ++d) {
    if (std::abs(d - best) > 2) rival = std::max(rival, scores[static_cast<size_t>(d - first)]);
  }
  if (top - rival < options.min_correlation_margin) return std::nullopt;
  const float before = scores[static_cast<size_t>(best - 1 - first)], after = scores[static_cast<size_t>(best + 1 - first)];
  const float curvature = before - 2 * top + after;
  const double offset = curvature < 0 ? 0.5 * (before - after) / curvature : 0.0;
  return rightAt(best + std::clamp(offset, -0.5, 0.5));
}

}  // namespace

StereoSearch::StereoSearch(const EpipolarCurves& curves)
    : curves_(curves),
      left_tables_(curves.rectification().remapTables(Side::kLeft, Channel::kGreen)),
      right_tables_(curves.rectification().remapTables(Side::kRight, Channel::kGreen)) {}

cv::Mat StereoSearch::pseudoRectified(Side side, const cv::Mat& raw) const {
  const auto& tables = side == Side::kLeft ? left_tables_ : right_tables_;
  cv::Mat fine, out;
  raw.convertTo(fine, CV_32F);
  cv::remap(fine, out, tables.first, tables.second, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

cv::Mat featureLuminance(const cv::Mat& image, double clahe_clip_limit) {
  cv::Mat colour = image, grey;
  if (image.channels() == 4) cv::cvtColor(image, colour, cv::COLOR_BGRA2BGR);
  if (colour.channels() == 3) {
    cv::transform(colour, grey, cv::Matx13f(1 / 3.0f, 1 / 3.0f, 1 / 3.0f));
  } else {
    grey = colour;
  }
  if (grey.depth() == CV_16U) grey.convertTo(grey, CV_8U, 1.0 / 257);
  if (grey.type() != CV_8UC1) throw InputError("features: an 8 or 16-bit grey or colour image is needed");
  cv::Mat equalised;
  cv::createCLAHE(clahe_clip_limit, cv::Size(8, 8))->apply(grey, equalised);
  return equalised;
}

cv::Mat1f matchingChannel(const cv::Mat& image) {
  cv::Mat green = image;
  if (image.channels() >= 3) cv::extractChannel(image, green, 1);  // BGR(A): green is the second
  if (green.channels() != 1 || (green.depth() != CV_8U && green.depth() != CV_16U)) {
    throw InputError("features: an 8 or 16-bit grey or colour image is needed");
  }
  cv::Mat1f values;
  green.convertTo(values, CV_32F, green.depth() == CV_16U ? 1.0 / 257 : 1.0);
  return values;
}

std::vector<size_t> bestLandmarkPerCell(const StereoFeatures& features, int cell_px) {
  std::map<std::pair<int, int>, size_t> best_of_cell;
  for (size_t i = 0; i < features.size(); ++i) {
    const std::pair<int, int> cell{static_cast<int>(features.left_pixels[i].x()) / cell_px,
                                   static_cast<int>(features.left_pixels[i].y()) / cell_px};
    const auto [at, inserted] = best_of_cell.emplace(cell, i);
    if (!inserted && features.covariances[i].trace() < features.covariances[at->second].trace()) at->second = i;
  }
  std::vector<size_t> chosen;
  for (const auto& [cell, i] : best_of_cell) chosen.push_back(i);
  return chosen;
}

std::optional<DepthBand> landmarkDepthBand(const StereoFeatures& features, double margin) {
  if (features.size() < 50) return std::nullopt;
  std::vector<double> depths;
  for (const Eigen::Vector3d& point : features.points) depths.push_back(point.z());
  std::sort(depths.begin(), depths.end());
  const double nearest = depths[depths.size() * 2 / 100], farthest = depths[depths.size() * 98 / 100];
  return DepthBand{nearest / margin, farthest * margin};
}

StereoFeatures detectStereoFeatures(const cv::Mat& left, const cv::Mat& right, const StereoSearch& search,
                                    const StereoFeatureOptions& options, const std::optional<DepthBand>& band) {
  const PseudoRectification& rectification = search.rectification();
  const ImageSize& size = rectification.imageSize();
  for (const cv::Mat* image : {&left, &right}) {
    if (image->cols != size.width || image->rows != size.height) {
      throw InputError("features: the images are " + std::to_string(image->cols) + " x " +
                       std::to_string(image->rows) + " px, the rig's cameras " + std::to_string(size.width) + " x " +
                       std::to_string(size.height));
    }
  }
  // Corners are found in the left image only: the right one is searched
  // along the curves by its windows.
  const cv::Mat left_luminance = featureLuminance(left, options.clahe_clip_limit);
  const int cells = ((size.width + options.cell_px - 1) / options.cell_px) *
                    ((size.height + options.cell_px - 1) / options.cell_px);
  // Four times what the cells keep, so that each cell has corners to choose from.
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(4 * cells * options.per_cell, 1.2f, options.pyramid_levels, 31, 0, 2,
                                               cv::ORB::HARRIS_SCORE, 31, options.fast_threshold);
  std::vector<cv::KeyPoint> corners;
  orb->detect(left_luminance, corners);
  corners = strongestPerCell(std::move(corners), options.cell_px, options.per_cell);
  cv::Mat descriptors;
  orb->compute(left_luminance, corners, descriptors);  // drops corners too near the border

  StereoFeatures features;
  features.left_image = matchingChannel(left);
  features.right_image = matchingChannel(right);
  const cv::Mat1f left_pseudo = search.pseudoRectified(Side::kLeft, features.left_image);
  const cv::Mat1f right_pseudo = search.pseudoRectified(Side::kRight, features.right_image);
  struct Found {
    bool found = false;
    Eigen::Vector2d right_pixel;
    Triangulation point;
  };
  std::vector<Found> found(corners.size());
  const StereoRig& rig = rectification.rig();
#pragma omp parallel for schedule(dynamic, 16)
  for (size_t i = 0; i < corners.size(); ++i) {
    const Eigen::Vector2d left_pixel(corners[i].pt.x, corners[i].pt.y);
    const std::optional<Eigen::Vector2d> left_at = rectification.pseudoFromRaw(Side::kLeft, left_pixel, Channel::kGreen);
    if (!left_at) continue;
    const std::optional<Eigen::Vector2d> right_at =
        partnerAlongCurve(*left_at, left_pseudo, right_pseudo, search.curves(), options, band);
    if (!right_at) continue;
    const std::optional<Eigen::Vector2d> right_pixel = rectification.rawFromPseudo(Side::kRight, *right_at, Channel::kGreen);
    if (!right_pixel) continue;
    const std::optional<Triangulation> point =
        triangulate(rig, left_pixel, *right_pixel, Channel::kGreen, options.pixel_sigma_px);
    if (!point || !(point->left_error_px <= options.max_reprojection_px) ||
        !(point->right_error_px <= options.max_reprojection_px)) {
      continue;
    }
    found[i] = {true, *right_pixel, *point};
  }

  features.corners = static_cast<int>(corners.size());
  std::vector<int> kept_rows;
  for (size_t i = 0; i < corners.size(); ++i) {
    if (!found[i].found) continue;
    features.left_pixels.emplace_back(corners[i].pt.x, corners[i].pt.y);
    features.right_pixels.push_back(found[i].right_pixel);
    features.points.push_back(found[i].point.point_in_left);
    features.covariances.push_back(found[i].point.covariance);
    kept_rows.push_back(static_cast<int>(i));
  }
  features.descriptors.create(static_cast<int>(kept_rows.size()), descriptors.cols, CV_8U);
  for (size_t k = 0; k < kept_rows.size(); ++k) {
    descriptors.row(kept_rows[k]).copyTo(features.descriptors.row(static_cast<int>(k)));
  }
  return features;
}

}  // namespace hullmap
