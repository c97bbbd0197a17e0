// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <vector>

#include "radiometry/lighting_model.h"
#include "geometry/face_visibility.h"

namespace hullmap {

// The spread of distances, beyond what the image position explains, at
// which an error of 1 % in the modelled brightness, changing over that
// spread, moves beta by at most 0.1 per m: 0.01 / (2 x 0.05 m).
constexpr double kIdentifyingDistanceSpread = 0.05;

struct LightingFit {
  LightingModel model;
  long observations = 0;                  // (face, view, channel) brightnesses that entered the fit
  long outliers = 0;                      // ... of those left out of the second pass
  size_t faces = 0;                       // faces seen in two views or more
  std::array<double, 3> residual_rms{};   // of log brightness, per channel, after the second pass
  // How far to trust each channel's beta (solveWithinFaces in the .cpp):
  // its standard error, clustered by face, and the spread of the views'
  // distances that their pixels' positions leave unexplained. Where that
  // spread is under kIdentifyingDistanceSpread, beta is not identified:
  // the fitted beta and flat field together still describe the
  // brightness at the distances the dive was flown at, but beta alone is
  // not the water's.
  std::array<double, 3> attenuation_standard_error_per_m{};
  std::array<double, 3> independent_distance_spread_m{};
  std::array<bool, 3> attenuation_identified{};
  // The views in which a face looks unlike itself in two or more others
  // that agree: an observation of it left out in some channel.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> disagreeing;  // face, view
};

// The lighting model (lighting_model.h) that best explains how bright each
// face appears in the many views that see it: each (face, view) gives,
// per channel, the mean of the 5 x 5 pixels round the projections in
// that channel of four points of the face (its centroid and a point
// towards each corner, 2/3 of the way out, as visibility tests them), as
// linear intensity; its log, less the
// known log cos(incidence) - 2 log r, is log albedo + log F(rho) - 2 beta
// r. The albedos are one unknown per face, taken out by subtracting each
// face's means (the fixed-effects estimator), which leaves a linear least
// squares problem in beta and the flat fields' coefficients alone, the
// face's different distances and pixel positions in its views telling
// them apart. A second pass leaves out the observations more than three
// robust deviations (and more than 3 % of brightness) from their face's
// median (a fish, a particle of marine snow, a shadow);
// where the face is seen three times or more, such a view is one its
// colour disagrees with, for the view selection to pass over.
// Observations too dark (below 8 of 255) or saturated (above 245) are not
// used. `image_of(view)` gives a view's BGR image, from several threads.
LightingFit fitLighting(const TriangleMesh& mesh, const std::vector<FrameView>& views,
                        const std::vector<std::vector<FaceView>>& visible,
                        const std::function<cv::Mat3b(size_t)>& image_of);

}  // namespace hullmap
