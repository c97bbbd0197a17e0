// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/refractive_stereo.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "dataset/image_file.h"
#include "dense_stereo/search_bounds.h"

namespace hullmap {
namespace {

using Side = PseudoRectification::Side;

PseudoRectificationOptions workingRange(const RefractiveStereoOptions& options) {
  if (!(options.min_depth_m > 0 && options.max_depth_m > options.min_depth_m && std::isfinite(options.max_depth_m))) {
    throw InputError("the depth range must be 0 < --min-depth-m < --max-depth-m");
  }
  PseudoRectificationOptions range;
  range.nearest_m = options.min_depth_m;
  range.farthest_m = options.max_depth_m;
  return range;
}

}  // namespace

cv::Mat remappedLuminance(const cv::Mat& raw, const ColourRemapTables& tables) {
  auto remapped = [&](int channel, int table) {
    cv::Mat plane, fine, out;
    if (raw.channels() >= 3) {
      cv::extractChannel(raw, plane, channel);
    } else {
      plane = raw;
    }
    plane.convertTo(fine, CV_16U, plane.depth() == CV_16U ? 1 : kFineGreyLevels);
    cv::remap(fine, out, tables[table].first, tables[table].second, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
              cv::Scalar(0));
    return out;
  };
  if (raw.channels() < 3) return remapped(0, 1);  // grey: the green channel's geometry
  cv::Mat sum(raw.rows, raw.cols, CV_32SC1, cv::Scalar(0));
  const bool one_geometry = tables[0].first.data == tables[1].first.data && tables[2].first.data == tables[1].first.data;
  if (one_geometry) {
    // Every channel through the same tables (in air): the three remapped
    // in one pass, each sample as its own remap gives it.
    cv::Mat colour, fine, out, planes[3];
    if (raw.channels() == 3) {
      colour = raw;
    } else {
      cv::cvtColor(raw, colour, cv::COLOR_BGRA2BGR);
    }
    colour.convertTo(fine, CV_16U, colour.depth() == CV_16U ? 1 : kFineGreyLevels);
    cv::remap(fine, out, tables[1].first, tables[1].second, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
    cv::split(out, planes);
    for (const cv::Mat& plane : planes) cv::add(sum, plane, sum, cv::noArray(), CV_32S);
  } else {
    for (int channel = 0; channel < 3; ++channel) cv::add(sum, remapped(channel, channel), sum, cv::noArray(), CV_32S);
  }
  cv::Mat luminance;
  sum.convertTo(luminance, CV_16U, 1.0 / 3);
  return luminance;
}

RefractiveStereo::RefractiveStereo(const StereoRig& rig, const RefractiveStereoOptions& options)
    : rectification_(rig, workingRange(options)),
      curves_(rectification_),
      matching_(options.matching),
      refinement_(options.refinement) {
  // Search from the far end's disparity at the image centre, a few
  // disparities short of it for the rest of the image.
  const Eigen::Vector2d centre = rectification_.principalPoint();
  const std::optional<Eigen::Vector2d> far = curves_.exactRightPixel(centre, options.max_depth_m);
  if (!far) throw InputError("the far end of the depth range is not seen by both cameras");
  matching_.min_disparity = std::max(0, static_cast<int>(std::floor(centre.x() - far->x())) - 4);
  if (!curves_.areRows()) bends_ = curves_.bendTable(matching_.min_disparity, matching_.disparities);
  for (Side side : {Side::kLeft, Side::kRight}) {
    auto& side_maps = maps_[side == Side::kLeft ? 0 : 1];
    const RefractiveCamera& camera = side == Side::kLeft ? rig.left : rig.right;
    const RefractiveIndices& green = camera.media()[Channel::kGreen];
    // OpenCV's channel order is blue, green, red. A channel that meets the
    // indices green meets (in air, every one) shares green's tables: each
    // is an exact projection per pixel, most of this constructor's time.
    side_maps[1] = rectification_.remapTables(side, Channel::kGreen);
    for (const auto& [index, channel] : {std::pair{0, Channel::kBlue}, std::pair{2, Channel::kRed}}) {
      const RefractiveIndices& own = camera.media()[channel];
      const bool as_green = own.air == green.air && own.port == green.port && own.water == green.water;
      side_maps[index] = as_green ? side_maps[1] : rectification_.remapTables(side, channel);
    }
  }
  const ImageSize& size = rig.left.imageSize();
  for (int side = 0; side < 2; ++side) {
    matchable_[side] = matchablePixels(maps_[side][1].first, maps_[side][1].second, size, matching_);
  }
  raw_to_pseudo_x_.create(size.height, size.width, CV_32FC1);
  raw_to_pseudo_y_.create(size.height, size.width, CV_32FC1);
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const std::optional<Eigen::Vector2d> pseudo = rectification_.pseudoFromRaw(Side::kLeft, Eigen::Vector2d(u, v), Channel::kGreen);
      raw_to_pseudo_x_.at<float>(v, u) = pseudo ? static_cast<float>(pseudo->x()) : -1.0f;
      raw_to_pseudo_y_.at<float>(v, u) = pseudo ? static_cast<float>(pseudo->y()) : -1.0f;
    }
  }
}

double RefractiveStereo::nearestDepthM() const {
  const Eigen::Vector2d centre = rectification_.principalPoint();
  const std::optional<double> depth =
      curves_.exactDepth(centre, matching_.min_disparity + matching_.disparities - 1);
  return depth ? *depth : NAN;
}

cv::Mat RefractiveStereo::pseudoRectified(Side side, const cv::Mat& raw) const {
  return remappedLuminance(raw, maps_[side == Side::kLeft ? 0 : 1]);
}

StereoDepth RefractiveStereo::compute(const cv::Mat& left, const cv::Mat& right, MatchingWorkspace* workspace) const {
  const ImageSize& size = rectification_.imageSize();
  for (const cv::Mat* image : {&left, &right}) {
    if (image->cols != size.width || image->rows != size.height) {
      throw InputError("the images are " + std::to_string(image->cols) + " x " + std::to_string(image->rows) +
                       " px, the rig's cameras " + std::to_string(size.width) + " x " + std::to_string(size.height));
    }
  }
  StereoDepth result;
  const cv::Mat pseudo_left = pseudoRectified(Side::kLeft, left), pseudo_right = pseudoRectified(Side::kRight, right);
  result.pseudo = matchSemiGlobal(pseudo_left, pseudo_right, bends(), matching_, workspace);
  keepMatchesSearchedInsideThePictures(result.pseudo, matchable_[0], matchable_[1], bends(), matching_);
  refineDisparities(pseudo_left, pseudo_right, curves_.areRows() ? nullptr : &curves_, refinement_, result.pseudo);
  result.depth = rawDepth(result.pseudo.disparity);
  result.confidence = cv::Mat1f(size.height, size.width, 0.0f);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      if (!(result.depth(v, u) > 0)) continue;
      const int x = static_cast<int>(std::lround(raw_to_pseudo_x_.at<float>(v, u)));
      const int y = static_cast<int>(std::lround(raw_to_pseudo_y_.at<float>(v, u)));
      result.confidence(v, u) = result.pseudo.confidence(y, x);
    }
  }
  return result;
}

cv::Mat1f RefractiveStereo::rawDepth(const cv::Mat1f& disparity) const {
  // Each raw left pixel takes the disparity at its pseudo-rectified
  // position: bilinear where the four pixels round it agree within one
  // disparity (one surface), else the nearest one's.
  const ImageSize& size = rectification_.imageSize();
  cv::Mat1f depth_map(size.height, size.width, 0.0f);
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const float px = raw_to_pseudo_x_.at<float>(v, u), py = raw_to_pseudo_y_.at<float>(v, u);
      if (px < 0 || py < 0 || px > size.width - 1 || py > size.height - 1) continue;
      const int x0 = std::min(static_cast<int>(px), size.width - 2), y0 = std::min(static_cast<int>(py), size.height - 2);
      const float fx = px - x0, fy = py - y0;
      const float d00 = disparity(y0, x0), d10 = disparity(y0, x0 + 1), d01 = disparity(y0 + 1, x0),
                  d11 = disparity(y0 + 1, x0 + 1);
      float d;
      const bool all_valid = std::isfinite(d00) && std::isfinite(d10) && std::isfinite(d01) && std::isfinite(d11);
      if (all_valid && std::max({d00, d10, d01, d11}) - std::min({d00, d10, d01, d11}) <= 1) {
        d = (1 - fy) * ((1 - fx) * d00 + fx * d10) + fy * ((1 - fx) * d01 + fx * d11);
      } else {
        d = disparity(static_cast<int>(std::lround(py)), static_cast<int>(std::lround(px)));
      }
      if (!std::isfinite(d)) continue;
      const double depth = curves_.depth(px, py, d);
      if (depth > 0 && std::isfinite(depth)) depth_map(v, u) = static_cast<float>(depth);
    }
  }
  return depth_map;
}

}  // namespace hullmap
