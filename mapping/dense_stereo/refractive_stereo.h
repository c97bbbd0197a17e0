// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "dense_stereo/semi_global_matching.h"
#include "dense_stereo/subpixel_refinement.h"
#include "stereo/epipolar_curves.h"
#include "stereo/pseudo_rectification.h"

namespace hullmap {

// Dense depth from one stereo pair of a refractive rig:
// 1. both raw images pseudo-rectified (lens distortion, refraction at the
//    reference distance and rectification in one remap) in the green
//    channel, which the rig's model is referred to and which carries none
//    of the red and blue fringes a port adds;
// 2. semi-global matching along the epipolar curves, keeping the pixels
//    whose whole search runs inside the right image's picture
//    (search_bounds.h);
// 3. each match refined to a fraction of a disparity on the grey values
//    (subpixel_refinement.h), along the same curves;
// 4. each raw left pixel's depth from the disparity at its pseudo-rectified
//    position, through the curves' depth model (exact to 0.1 %).
// The disparities searched start at the far end of the depth range; with
// `disparities` levels the near end may be cut (nearestDepthM says where).
// cv::remap's tables (x, y) for each colour, in OpenCV's order: blue, green, red.
using ColourRemapTables = std::array<std::pair<cv::Mat, cv::Mat>, 3>;

// A raw image (colour BGR or grey, 8 or 16 bit) remapped as the matcher
// sees it: each colour through its own channel's tables, then averaged to
// luminance; a grey image through green's. Outside the raw image: black.
//
// 16-bit, in 256ths of an 8-bit grey level (kFineGreyLevels, as the
// matcher takes them; a 16-bit raw image as it is). Why: a fresh coat of
// paint has a texture of 1.3 to 1.7 % of its brightness, two to four grey
// levels, and the interpolation of the remap, the average of three
// colours and the blur before the census each make fractions of a level
// that rounding to whole levels would throw away. On 13 frames of the demo dive, with the matcher's
// present defaults, the same images rounded to 8 bits gave depth for
// 68.4 % of the covisible pixels, 8.0 % of them more than 1 % off, and a
// median error of 1.1 mm; kept fine, 73.9 %, 1.7 % and 0.7 mm.
cv::Mat remappedLuminance(const cv::Mat& raw, const ColourRemapTables& tables);

struct RefractiveStereoOptions {
  double min_depth_m = 0.3;
  double max_depth_m = 3.0;
  SemiGlobalOptions matching;  // its min_disparity is set from max_depth_m
  SubpixelRefinementOptions refinement;
};

struct StereoDepth {
  cv::Mat1f depth;          // raw left image geometry: z in the left camera frame, m; 0 = invalid
  cv::Mat1f confidence;     // the same geometry, 0 to 1
  DisparityMap pseudo;      // in pseudo-rectified left geometry
};

class RefractiveStereo {
 public:
  // Throws InputError for a rig that cannot be pseudo-rectified or a depth range that is not one.
  RefractiveStereo(const StereoRig& rig, const RefractiveStereoOptions& options = {});

  // `left`, `right`: raw images of the rig's size, colour (BGR) or grey,
  // 8 or 16 bit. With a workspace the matcher reuses its memory (one per
  // pair computed at a time).
  StereoDepth compute(const cv::Mat& left, const cv::Mat& right, MatchingWorkspace* workspace = nullptr) const;
  // A raw image pseudo-rectified, as the matcher sees it (16-bit fine
  // grey, remappedLuminance): each colour through its own channel's map,
  // which undoes the port's lateral chromatic aberration (exactly at the
  // reference distance), then averaged to luminance, so that red-blue
  // fringes neither blur nor bias the match while every channel's texture
  // counts (a red antifouling paint shows little in green alone); grey
  // images as they are.
  cv::Mat pseudoRectified(PseudoRectification::Side side, const cv::Mat& raw) const;
  // A pseudo-rectified disparity map (NaN where invalid) as depth in the
  // raw left image's pixels (0 where invalid), through the depth model.
  cv::Mat1f rawDepth(const cv::Mat1f& disparity) const;

  const PseudoRectification& rectification() const { return rectification_; }
  // The pseudo-rectified pixels that can be matched (search_bounds.h): left (0) and right (1).
  const cv::Mat1b& matchable(PseudoRectification::Side side) const {
    return matchable_[side == PseudoRectification::Side::kLeft ? 0 : 1];
  }
  const EpipolarCurves& curves() const { return curves_; }
  const SemiGlobalOptions& matching() const { return matching_; }
  const SubpixelRefinementOptions& refinement() const { return refinement_; }
  // The bends the matcher follows; null where the curves are rows (a rig in air).
  const BendTable* bends() const { return curves_.areRows() ? nullptr : &bends_; }
  // The depth at the largest disparity searched, at the image centre.
  double nearestDepthM() const;
  size_t modelMemoryBytes() const { return curves_.memoryBytes() + bends_.memoryBytes(); }

 private:
  PseudoRectification rectification_;
  EpipolarCurves curves_;
  SemiGlobalOptions matching_;
  SubpixelRefinementOptions refinement_;
  BendTable bends_;
  // pseudo -> raw, per side and colour (OpenCV's order: blue, green, red)
  std::array<ColourRemapTables, 2> maps_;
  cv::Mat raw_to_pseudo_x_, raw_to_pseudo_y_;          // raw left -> pseudo (green)
  std::array<cv::Mat1b, 2> matchable_;
};

}  // namespace hullmap
