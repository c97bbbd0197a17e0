// SPDX-License-Identifier: GPL-3.0-or-later
#include "stereo/epipolar_curves.h"

#include <Eigen/QR>
#include <algorithm>
#include <climits>
#include <cmath>

#include "core/error.h"

namespace hullmap {
namespace {

using Side = PseudoRectification::Side;

// One exact sample of a node's curve.
struct CurveSample {
  double disparity, bend, inverse_depth;
};

}  // namespace

EpipolarCurves::EpipolarCurves(const PseudoRectification& rectification, const EpipolarCurveOptions& options)
    : rectification_(rectification), along_rows_(!rectification.refracts()), cell_px_(options.cell_px) {
  if (options.cell_px < 1 || options.depth_samples < 4 * (kDegree + 1)) {
    throw InputError("epipolar curves: cells of at least 1 px and at least " + std::to_string(4 * (kDegree + 1)) +
                     " depth samples");
  }
  if (along_rows_) return;  // the closed form needs no nodes
  const ImageSize& size = rectification.imageSize();
  columns_ = (size.width - 2) / cell_px_ + 2;  // the last node at or beyond the last pixel
  rows_ = (size.height - 2) / cell_px_ + 2;
  nodes_.resize(static_cast<size_t>(columns_ * rows_));

  // The exact curves at every node, at depths spread evenly in 1 / z.
  std::vector<std::vector<CurveSample>> samples(nodes_.size());
  const double near = rectification.nearestM(), far = rectification.farthestM();
#pragma omp parallel for schedule(dynamic, 4)
  for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
    const Eigen::Vector2d left((n % columns_) * cell_px_, (n / columns_) * cell_px_);
    for (int k = 0; k < options.depth_samples; ++k) {
      const double inverse_depth = 1 / far + (1 / near - 1 / far) * k / (options.depth_samples - 1);
      const std::optional<Eigen::Vector2d> right = exactRightPixel(left, 1 / inverse_depth);
      // Only where the right image can hold the match (a cell beyond its
      // edge kept, for the interpolation): far outside the view the rays
      // turn steep and the curve with them.
      if (!right || right->x() < -cell_px_ || right->x() > size.width - 1 + cell_px_ || right->y() < -cell_px_ ||
          right->y() > size.height - 1 + cell_px_) {
        continue;
      }
      samples[n].push_back({left.x() - right->x(), right->y() - left.y(), inverse_depth});
    }
  }
  // One disparity scale for all nodes: [-1, 1] over every disparity seen.
  double lowest = INFINITY, highest = -INFINITY;
  std::vector<bool> fitted(nodes_.size());
  for (size_t n = 0; n < nodes_.size(); ++n) {
    fitted[n] = static_cast<int>(samples[n].size()) >= kLeastSamples;
    for (const CurveSample& sample : samples[n]) {
      lowest = std::min(lowest, sample.disparity);
      highest = std::max(highest, sample.disparity);
    }
  }
  if (std::none_of(fitted.begin(), fitted.end(), [](bool f) { return f; })) {
    throw InputError("epipolar curves: no pixel of the left image has its match in the right image over the working range");
  }
  disparity_offset_ = 0.5 * (lowest + highest);
  disparity_scale_ = highest > lowest ? 2 / (highest - lowest) : 1;
  // Least squares per node, on the shared scale.
  for (size_t n = 0; n < nodes_.size(); ++n) {
    if (!fitted[n]) continue;
    const std::vector<CurveSample>& curve = samples[n];
    // Nodes that see matches over a short stretch only (near the left
    // edge) get a lower degree: a quartic on a few samples would swing
    // between them.
    const int degree = std::clamp(static_cast<int>(curve.size()) / 4 - 1, 1, kDegree);
    Eigen::MatrixXd design(curve.size(), degree + 1);
    Eigen::VectorXd bends(curve.size()), inverse_depths(curve.size());
    for (size_t k = 0; k < curve.size(); ++k) {
      const double t = scaled(curve[k].disparity);
      double power = 1;
      for (int i = 0; i <= degree; ++i, power *= t) design(k, i) = power;
      bends(k) = curve[k].bend;
      inverse_depths(k) = curve[k].inverse_depth;
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
    const Eigen::VectorXd bend = qr.solve(bends), inverse_depth = qr.solve(inverse_depths);
    Node& node = nodes_[n];
    for (int i = 0; i <= degree; ++i) {
      node.bend[i] = static_cast<float>(bend(i));
      node.inverse_depth[i] = static_cast<float>(inverse_depth(i));
    }
    // The samples run from far (small disparity) to near.
    const auto [low, high] = std::minmax(curve.front().disparity, curve.back().disparity);
    node.far_disparity = static_cast<float>(low);
    node.near_disparity = static_cast<float>(high);
  }
  // Nodes whose matches all fall outside the right image (along the left
  // image's left edge, where the right camera does not look) take the
  // curve of the nearest fitted node, for the interpolation next to them.
  for (size_t n = 0; n < nodes_.size(); ++n) {
    if (fitted[n]) continue;
    const int column = static_cast<int>(n) % columns_, row = static_cast<int>(n) / columns_;
    int best = -1, best_distance = INT_MAX;
    for (size_t m = 0; m < nodes_.size(); ++m) {
      if (!fitted[m]) continue;
      const int dc = static_cast<int>(m) % columns_ - column, dr = static_cast<int>(m) / columns_ - row;
      if (dc * dc + dr * dr < best_distance) {
        best_distance = dc * dc + dr * dr;
        best = static_cast<int>(m);
      }
    }
    nodes_[n] = nodes_[static_cast<size_t>(best)];
  }
}

std::optional<Eigen::Vector2d> EpipolarCurves::exactRightPixel(const Eigen::Vector2d& left_pseudo, double depth_m) const {
  const std::optional<Eigen::Vector2d> left_raw = rectification_.rawFromPseudo(Side::kLeft, left_pseudo, Channel::kGreen);
  if (!left_raw) return std::nullopt;
  const std::optional<Ray> ray = rectification_.rawWaterRay(Side::kLeft, *left_raw, Channel::kGreen);
  if (!ray) return std::nullopt;
  const std::optional<Eigen::Vector3d> point = ray->pointAtZ(depth_m);
  if (!point) return std::nullopt;
  const StereoRig& rig = rectification_.rig();
  const std::optional<Eigen::Vector2d> right_raw =
      rig.right.projectToImagePlane(rig.right_from_left * *point, Channel::kGreen);
  if (!right_raw) return std::nullopt;
  return rectification_.pseudoFromRaw(Side::kRight, *right_raw, Channel::kGreen);
}

std::optional<double> EpipolarCurves::exactDepth(const Eigen::Vector2d& left_pseudo, double disparity) const {
  // Disparity is nearly linear in 1 / z: the secant method on the inverse
  // depth, from the model's guess.
  const double target = left_pseudo.x() - disparity;
  auto miss = [&](double inverse_depth) -> std::optional<double> {
    const std::optional<Eigen::Vector2d> right = exactRightPixel(left_pseudo, 1 / inverse_depth);
    if (!right) return std::nullopt;
    return right->x() - target;
  };
  const double guess = 1 / depth(left_pseudo.x(), left_pseudo.y(), disparity);
  double a = std::isfinite(guess) && guess > 0 ? guess : 1 / rectification_.referenceDistanceM();
  double b = a * 1.01;
  std::optional<double> fa = miss(a), fb = miss(b);
  for (int iteration = 0; iteration < 40 && fa && fb; ++iteration) {
    if (std::abs(*fb) < 1e-6) return 1 / b;
    if (*fb == *fa) return std::nullopt;
    const double next = b - *fb * (b - a) / (*fb - *fa);
    if (!(next > 0)) return std::nullopt;  // beyond infinity: no depth has this disparity
    a = b;
    fa = fb;
    b = next;
    fb = miss(b);
  }
  return std::nullopt;
}

EpipolarCurves::Neighbourhood EpipolarCurves::around(double u, double v) const {
  const double gu = u / cell_px_, gv = v / cell_px_;
  const int i = std::clamp(static_cast<int>(std::floor(gu)), 0, columns_ - 2);
  const int j = std::clamp(static_cast<int>(std::floor(gv)), 0, rows_ - 2);
  const double fu = std::clamp(gu - i, 0.0, 1.0), fv = std::clamp(gv - j, 0.0, 1.0);
  const Node* base = &nodes_[static_cast<size_t>(j * columns_ + i)];
  return {{base, base + 1, base + columns_, base + columns_ + 1},
          {(1 - fu) * (1 - fv), fu * (1 - fv), (1 - fu) * fv, fu * fv}};
}

double EpipolarCurves::evaluate(const Coefficients& c, double t) {
  double value = 0;
  for (int i = kDegree; i >= 0; --i) value = value * t + c[i];
  return value;
}

double EpipolarCurves::depthAlongRows(double u, double v, double disparity) const {
  if (!(disparity > 0)) return INFINITY;
  // The virtual pinhole's ray of the pixel, at the rectified depth f b / d,
  // back in the left camera's frame.
  const double focal = rectification_.focalPx();
  const Eigen::Vector2d centre = rectification_.principalPoint();
  const Eigen::Vector3d in_rectified =
      rectification_.baselineM() / disparity * Eigen::Vector3d(u - centre.x(), v - centre.y(), focal);
  return (rectification_.rectifiedFromLeft().inverse() * in_rectified).z();
}

std::pair<double, double> EpipolarCurves::disparityRange(double u, double v) const {
  if (along_rows_) {
    // Depth is b / d times the left z of the rectified point at b = d = 1.
    const double unit = depthAlongRows(u, v, 1.0);
    return {unit / rectification_.farthestM(), unit / rectification_.nearestM()};
  }
  const Neighbourhood n = around(u, v);
  double far = 0, near = 0;
  for (int k = 0; k < 4; ++k) {
    far += n.weight[k] * n.node[k]->far_disparity;
    near += n.weight[k] * n.node[k]->near_disparity;
  }
  return {far, near};
}

double EpipolarCurves::bend(double u, double v, double disparity) const {
  if (along_rows_) return 0;
  const Neighbourhood n = around(u, v);
  double value = 0;
  for (int k = 0; k < 4; ++k) {
    const Node& node = *n.node[k];
    value += n.weight[k] * evaluate(node.bend, scaled(std::clamp(disparity, static_cast<double>(node.far_disparity),
                                                                 static_cast<double>(node.near_disparity))));
  }
  return value;
}

double EpipolarCurves::depth(double u, double v, double disparity) const {
  if (along_rows_) return depthAlongRows(u, v, disparity);
  const Neighbourhood n = around(u, v);
  const double t = scaled(disparity);
  double inverse_depth = 0;
  for (int k = 0; k < 4; ++k) inverse_depth += n.weight[k] * evaluate(n.node[k]->inverse_depth, t);
  return inverse_depth > 0 ? 1 / inverse_depth : INFINITY;
}

BendTable EpipolarCurves::bendTable(int first, int disparities) const {
  BendTable table;
  table.cell_px = cell_px_;
  table.columns = columns_;
  table.rows = rows_;
  table.first = first;
  table.disparities = disparities;
  table.values.resize(nodes_.size() * static_cast<size_t>(disparities));
  for (size_t n = 0; n < nodes_.size(); ++n) {
    const Node& node = nodes_[n];
    for (int d = 0; d < disparities; ++d) {
      const double held = std::clamp(static_cast<double>(first + d), static_cast<double>(node.far_disparity),
                                     static_cast<double>(node.near_disparity));
      table.values[n * disparities + d] = static_cast<float>(evaluate(node.bend, scaled(held)));
    }
  }
  return table;
}

size_t EpipolarCurves::memoryBytes() const { return nodes_.size() * sizeof(Node); }

}  // namespace hullmap
