// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "stereo/epipolar_curves.h"

namespace hullmap {

// The landmarks of one stereo frame: corners of the left image found again
// in the right one along their modelled epipolar curve (the thesis'
// potential stereo correspondence list, chapter 12), each triangulated
// through the exact refractive model with its covariance.
//
// Why the right image is searched, not its corners: on a hull's faint
// paint few corners are found again in the other view (on the demo dive
// one left ORB corner in twelve had a right corner along its curve within
// 64 bits of its descriptor), while the grey values along the curve hold
// the partner wherever both cameras see the point. So each left corner's
// window of the pseudo-rectified left image is compared with the windows
// along its curve in the pseudo-rectified right image (zero-mean
// normalised cross-correlation over the working range's disparities), as
// the dense stereo matches its pixels.
struct StereoFeatureOptions {
  // Corners are kept per square cell of the image, the strongest first, so
  // that a few bright spots (marine snow, a barnacle field) do not take
  // every feature and the pose is held by the whole view.
  int cell_px = 32;
  int per_cell = 6;
  int pyramid_levels = 4;          // ORB's scales, 1.2 apart
  int fast_threshold = 5;          // ORB's FAST threshold, on the equalised image
  double clahe_clip_limit = 3.0;   // contrast-limited equalisation (8 x 8 tiles)
  int window_radius_px = 6;        // the correlation window: 2 r + 1 a side
  double min_correlation = 0.8;
  // The best disparity must beat every other one more than 2 disparities
  // away by this much: on a repeating pattern (a grating) there is no
  // telling which bar is the partner.
  double min_correlation_margin = 0.05;
  double max_reprojection_px = 1.5;  // after triangulation, in either image
  double pixel_sigma_px = 0.5;     // corner noise, for the covariance
};

struct StereoFeatures {
  std::vector<Eigen::Vector2d> left_pixels, right_pixels;  // raw pixels
  cv::Mat descriptors;                          // ORB of the left corner, a row per feature (CV_8U, 32 bytes)
  std::vector<Eigen::Vector3d> points;          // left camera frame, m
  std::vector<Eigen::Matrix3d> covariances;     // m^2
  int corners = 0;                              // left corners found, before the stereo search
  // Both raw images as their windows are compared (matchingChannel), for
  // the landmarks' windows to be found again in other frames.
  cv::Mat1f left_image, right_image;
  size_t size() const { return points.size(); }
};

// What the search needs of a rig, built once for a dive's water: its
// pseudo-rectification, epipolar curves and remap tables (green).
class StereoSearch {
 public:
  explicit StereoSearch(const EpipolarCurves& curves);
  const EpipolarCurves& curves() const { return curves_; }
  const PseudoRectification& rectification() const { return curves_.rectification(); }
  // A raw image (one channel, 8-bit or float) as the pseudo-rectified camera sees it.
  cv::Mat pseudoRectified(PseudoRectification::Side side, const cv::Mat& raw) const;

 private:
  const EpipolarCurves& curves_;
  std::pair<cv::Mat, cv::Mat> left_tables_, right_tables_;
};

// The luminance the corners are found on: the mean of the colour
// channels, equalised by CLAHE so that the paint's faint texture and the
// edges in a dark corner of the view count like those in its bright middle.
cv::Mat featureLuminance(const cv::Mat& image, double clahe_clip_limit);

// The image the landmarks' windows are compared in, left with right and
// frame with frame: the green channel, the one the camera model traces,
// as the camera recorded it (float). In the mean of the channels a
// corner's window lies where the port's chromatic aberration spreads red
// and blue about the green, differently in the two cameras; and CLAHE's
// tone curves change from tile to tile and between the two images, so a
// window's correlation follows their slopes. Either biases the stereo
// partner by hundredths of a pixel, which the motion turns into a drift:
// on the first 600 frames of the survey dive, matching in the equalised
// mean bent the trajectory by 4.5 degrees over the first 19 m transect
// (ATE 62 mm), in the recorded mean by 3.3 (46 mm), in the recorded green
// by 0.3 (6.2 mm).
cv::Mat1f matchingChannel(const cv::Mat& image);

// Where the surface is expected (left camera z, metres): the right image is
// searched only at the disparities between, within the working range. A
// frame's neighbour sees the hull at nearly its distance, and the band
// spares most of the search (on the demo dive 0.46 to 0.78 m are 41 of the
// working range's 234 disparities).
struct DepthBand {
  double nearest_m = 0, farthest_m = 0;
};

// The band of a frame's landmarks: their 2nd to 98th percentile of depth,
// widened by `margin` (nearest / margin to farthest * margin); nothing
// for fewer than 50 landmarks.
std::optional<DepthBand> landmarkDepthBand(const StereoFeatures& features, double margin = 1.3);

// One landmark per square cell of the left image, the one whose point is
// best known (its covariance's smallest trace): what a bundle adjustment
// or a loop closure follows, so that the whole view holds the pose and no
// cluster weighs more than its share. Indices into `features`.
std::vector<size_t> bestLandmarkPerCell(const StereoFeatures& features, int cell_px);

StereoFeatures detectStereoFeatures(const cv::Mat& left, const cv::Mat& right, const StereoSearch& search,
                                    const StereoFeatureOptions& options = {},
                                    const std::optional<DepthBand>& band = std::nullopt);

}  // namespace hullmap
