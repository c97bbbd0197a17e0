// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "stereo/pseudo_rectification.h"

namespace hullmap {

// The epipolar curves of a pseudo-rectified pair, and the depth each
// disparity means. In pseudo-rectified images a left pixel's match at
// disparity d (u_right = u_left - d) lies off its row by
// v_right - v_left = bend(u, v, d): zero at the reference distance, up to
// a pixel or two elsewhere in the working range, most near the image's
// edges. Disparity is not f b / d behind a port either: its depth comes
// from the exact model.
//
// The compact model: on a grid of nodes every `cell_px` pixels, the bend
// and the inverse depth (1 / z, z in the left camera frame) as quartic
// polynomials in the disparity (of lower degree where a node's matches
// span only a few samples), fitted by least squares to the exact
// curves at `depth_samples` depths spread evenly in 1 / z over the part
// of the working range where the right image can hold the match (far
// outside it the rays turn steep and the curves with them). A pixel's
// bend is the bilinear blend of its four nodes' curves, each held at its
// end value beyond the disparities it was fitted on (nodes near the left
// edge see only far matches); its inverse depth the blend of theirs.
// Nodes with no match in the right image at all take the nearest fitted
// node's curve.
//
// A rig whose ports bend no ray (in air) has rows for curves at every
// distance and the pinhole's depth, z = f b / d in the rectified frame:
// nothing is fitted then, and the model is that closed form.
struct EpipolarCurveOptions {
  int cell_px = 16;
  int depth_samples = 96;
};

// The bend at every whole disparity first .. first + disparities - 1 on the model's
// node grid, for a matcher that visits every pixel at every disparity:
// between nodes it is interpolated bilinearly, as the model itself is.
struct BendTable {
  int cell_px = 16;
  int columns = 0, rows = 0, first = 0, disparities = 0;
  std::vector<float> values;  // [row][column][disparity - first]

  const float* at(int column, int row) const {
    return values.data() + (static_cast<size_t>(row) * columns + column) * disparities;
  }
  size_t memoryBytes() const { return values.size() * sizeof(float); }
};

class EpipolarCurves {
 public:
  static constexpr int kDegree = 4;
  static constexpr int kLeastSamples = 4;  // a node with fewer is not fitted
  using Coefficients = std::array<float, kDegree + 1>;

  // Fits the model (in parallel). Throws InputError when no left pixel has
  // its match in the right image over the working range.
  explicit EpipolarCurves(const PseudoRectification& rectification, const EpipolarCurveOptions& options = {});

  const PseudoRectification& rectification() const { return rectification_; }
  // Whether the curves are rows at every distance (the rig refracts no ray).
  bool areRows() const { return along_rows_; }

  // Exact: where the point at depth `depth_m` (left camera z) seen by the
  // left pseudo-rectified pixel lands in the right pseudo-rectified image
  // (green). The right pixel may lie outside the image.
  std::optional<Eigen::Vector2d> exactRightPixel(const Eigen::Vector2d& left_pseudo, double depth_m) const;
  // Exact: the depth (left camera z) at which the left pixel's match lies
  // at the given disparity, solved on the left pixel's water ray to 1e-6 px.
  std::optional<double> exactDepth(const Eigen::Vector2d& left_pseudo, double disparity) const;

  // The model: the bend v_right - v_left and the depth at a disparity.
  double bend(double u, double v, double disparity) const;
  double depth(double u, double v, double disparity) const;
  // The disparities of the working range at a pixel: [farthest, nearest].
  std::pair<double, double> disparityRange(double u, double v) const;

  size_t memoryBytes() const;
  BendTable bendTable(int first, int disparities) const;

 private:
  struct Node {
    Coefficients bend{}, inverse_depth{};
    float near_disparity = 0, far_disparity = 0;
  };
  // The four nodes round a pixel and their bilinear weights.
  struct Neighbourhood {
    const Node* node[4];
    double weight[4];
  };
  Neighbourhood around(double u, double v) const;
  double scaled(double disparity) const { return (disparity - disparity_offset_) * disparity_scale_; }
  static double evaluate(const Coefficients& c, double t);

  // The rows' closed form: the depth of a match at `disparity`.
  double depthAlongRows(double u, double v, double disparity) const;

  PseudoRectification rectification_;
  bool along_rows_;
  int cell_px_;
  int columns_ = 0, rows_ = 0;  // nodes
  double disparity_offset_ = 0, disparity_scale_ = 1;
  std::vector<Node> nodes_;
};

}  // namespace hullmap
