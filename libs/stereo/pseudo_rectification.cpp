// SPDX-License-Identifier: GPL-3.0-or-later
#include "stereo/pseudo_rectification.h"

#include <cmath>

#include "core/error.h"

namespace hullmap {
namespace {

// The in-air angle of the near-axis rays that locate the paraxial
// viewpoint: small enough to be paraxial (the crossing moves by under
// 0.1 mm up to 5 degrees on the default rig), large enough to be well
// conditioned.
constexpr double kParaxialAngleRad = 2.0 * M_PI / 180;

// The water ray of the direction `in_air` (camera frame), unbounded by the image.
std::optional<Ray> waterRay(const RefractiveCamera& camera, const Eigen::Vector3d& in_air) {
  return camera.rayThroughPort(in_air.normalized(), Channel::kGreen);
}

// Where a camera's near-axis water rays cross its axis, the port's normal
// through the lens centre (camera frame), and the focal length in water
// those rays imply: four rays round the axis, averaged. Behind a flat port
// the viewpoint lies a few millimetres behind the lens; in air (every index
// equal) it is the lens centre and the focal length the lens'.
std::pair<Eigen::Vector3d, double> paraxialViewpoint(const RefractiveCamera& camera) {
  const Eigen::Vector3d& axis = camera.port().normal;
  // Two directions across the axis.
  const Eigen::Vector3d across = axis.unitOrthogonal(), across2 = axis.cross(across);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double focal = 0;
  int rays = 0;
  for (const Eigen::Vector3d& side : {across, Eigen::Vector3d(-across), across2, Eigen::Vector3d(-across2)}) {
    const Eigen::Vector3d in_air = std::cos(kParaxialAngleRad) * axis + std::sin(kParaxialAngleRad) * side;
    const std::optional<Ray> ray = waterRay(camera, in_air);
    if (!ray) continue;
    // The closest point of the axis {s axis} to the ray {o + u v}.
    const Eigen::Vector3d& o = ray->origin;
    const Eigen::Vector3d v = ray->direction.normalized();
    const double b = axis.dot(v), d = -axis.dot(o), e = -v.dot(o);
    const double denominator = 1 - b * b;
    if (!(denominator > 1e-12)) continue;
    centre += (b * e - d) / denominator * axis;
    // A pinhole with the lens' focal length would put this ray at
    // f tan(air angle) from the principal point; in water its angle is
    // smaller, and the focal length that keeps the pixel is larger.
    const double water_angle = std::acos(std::clamp(v.dot(axis), -1.0, 1.0));
    const Intrinsics& k = camera.lens().intrinsics();
    focal += 0.5 * (k.fx + k.fy) * std::tan(kParaxialAngleRad) / std::tan(water_angle);
    ++rays;
  }
  if (rays == 0) throw InputError("pseudo-rectification: no near-axis ray passes the port");
  return {centre / rays, focal / rays};
}

}  // namespace

bool PseudoRectification::refracts() const {
  for (const RefractiveCamera* camera : {&rig_.left, &rig_.right}) {
    const RefractiveIndices& green = camera->media()[Channel::kGreen];
    if (green.air != green.port || green.port != green.water) return true;
  }
  return false;
}

PseudoRectification::PseudoRectification(const StereoRig& rig, const PseudoRectificationOptions& options)
    : rig_(rig), options_(options), size_(rig.left.imageSize()) {
  if (!(options.nearest_m > 0 && options.farthest_m > options.nearest_m && std::isfinite(options.farthest_m))) {
    throw InputError("pseudo-rectification: the working range must be 0 < nearest < farthest");
  }
  // The bend grows with |1/z - 1/z_reference|: the harmonic midpoint
  // halves its largest value over the range.
  reference_m_ = 2 / (1 / options.nearest_m + 1 / options.farthest_m);
  const auto [left_centre, left_focal] = paraxialViewpoint(rig.left);
  const auto [right_centre, right_focal] = paraxialViewpoint(rig.right);
  left_centre_ = left_centre;
  right_centre_ = right_centre;
  focal_px_ = 0.5 * (left_focal + right_focal);

  // Rectified axes (as Bouguet's rectification chooses them): x along the
  // baseline between the virtual centres, z the mean of the optical axes
  // made square to it, y = z x x.
  const RigidTransform left_from_right = rig.right_from_left.inverse();
  const Eigen::Vector3d right_centre_in_left = left_from_right * right_centre_;
  const Eigen::Vector3d baseline = right_centre_in_left - left_centre_;
  baseline_m_ = baseline.norm();
  if (!(baseline_m_ > 1e-6)) throw InputError("pseudo-rectification: the two cameras are at the same place");
  const Eigen::Vector3d x = baseline / baseline_m_;
  const Eigen::Vector3d mean_axis = (Eigen::Vector3d::UnitZ() + left_from_right.rotation * Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d y = mean_axis.cross(x).normalized();
  const Eigen::Vector3d z = x.cross(y);
  Eigen::Matrix3d rectified_from_left_rotation;
  rectified_from_left_rotation << x.transpose(), y.transpose(), z.transpose();
  rectified_from_left_.rotation = Eigen::Quaterniond(rectified_from_left_rotation).normalized();
  rectified_from_left_.translation = -(rectified_from_left_.rotation * left_centre_);
  const RigidTransform left_from_rectified = rectified_from_left_.inverse();
  // The right virtual centre's rectified frame is the left one's moved by the baseline along x.
  RigidTransform shifted;
  shifted.translation = Eigen::Vector3d(baseline_m_, 0, 0);
  camera_from_rectified_[0] = left_from_rectified;
  camera_from_rectified_[1] = rig.right_from_left * left_from_rectified * shifted;
  for (int side = 0; side < 2; ++side) rectified_from_camera_[side] = camera_from_rectified_[side].inverse();

  // The principal point puts the two optical axes, on average, at the
  // image's centre. The focal length: a flat port squeezes the edges of
  // the view (a pinhole with the paraxial focal length would show the raw
  // image's edges well inside its own), so it is scaled up until the
  // midpoints of the raw images' edges reach the pseudo-rectified image's
  // edges (the nearest of them), which uses the image without cutting its
  // sides.
  Eigen::Vector2d axes_on_plane = Eigen::Vector2d::Zero();  // normalised: x / z, y / z
  for (Side side : {Side::kLeft, Side::kRight}) {
    const Eigen::Vector3d direction = cameraFromRectified(side).rotation.inverse() * Eigen::Vector3d::UnitZ();
    axes_on_plane += 0.5 * direction.head<2>() / direction.z();
  }
  const Eigen::Vector2d centre(0.5 * (size_.width - 1), 0.5 * (size_.height - 1));
  double focal = INFINITY;
  const double right_edge = size_.width - 1, bottom_edge = size_.height - 1;
  for (Side side : {Side::kLeft, Side::kRight}) {
    const Intrinsics& k = camera(side).lens().intrinsics();
    for (const Eigen::Vector2d& raw : {Eigen::Vector2d(0, k.cy), Eigen::Vector2d(right_edge, k.cy),
                                       Eigen::Vector2d(k.cx, 0), Eigen::Vector2d(k.cx, bottom_edge)}) {
      const std::optional<Eigen::Vector2d> on_plane = onReferencePlane(side, raw, Channel::kGreen);
      if (!on_plane) continue;
      // Where it lands is centre + f (on_plane - axes_on_plane): inside for f up to these.
      const Eigen::Vector2d offset = *on_plane - axes_on_plane;
      for (int i = 0; i < 2; ++i) {
        if (offset[i] < 0) focal = std::min(focal, -centre[i] / offset[i]);
        if (offset[i] > 0) focal = std::min(focal, centre[i] / offset[i]);
      }
    }
  }
  focal_px_ = std::isfinite(focal) ? std::max(focal, focal_px_) : focal_px_;
  principal_point_ = centre - focal_px_ * axes_on_plane;
}

Eigen::Vector3d PseudoRectification::virtualCentre(Side side) const {
  return side == Side::kLeft ? left_centre_ : right_centre_;
}

const RigidTransform& PseudoRectification::cameraFromRectified(Side side) const {
  return camera_from_rectified_[side == Side::kLeft ? 0 : 1];
}

std::optional<Eigen::Vector2d> PseudoRectification::rawFromPseudo(Side side, const Eigen::Vector2d& pseudo,
                                                                  Channel channel) const {
  const Eigen::Vector3d on_reference((pseudo.x() - principal_point_.x()) / focal_px_ * reference_m_,
                                     (pseudo.y() - principal_point_.y()) / focal_px_ * reference_m_, reference_m_);
  return camera(side).projectToImagePlane(cameraFromRectified(side) * on_reference, channel);
}

std::optional<Ray> PseudoRectification::rawWaterRay(Side side, const Eigen::Vector2d& raw, Channel channel) const {
  const RefractiveCamera& model = camera(side);
  const std::optional<Eigen::Vector3d> in_air = model.lens().backprojectToDirection(raw);
  if (!in_air) return std::nullopt;
  return model.rayThroughPort(*in_air, channel);
}

std::optional<Eigen::Vector2d> PseudoRectification::onReferencePlane(Side side, const Eigen::Vector2d& raw,
                                                                     Channel channel) const {
  const std::optional<Ray> ray = rawWaterRay(side, raw, channel);
  if (!ray) return std::nullopt;
  const RigidTransform& rectified_from_camera = rectified_from_camera_[side == Side::kLeft ? 0 : 1];
  const Eigen::Vector3d origin = rectified_from_camera * ray->origin;
  const Eigen::Vector3d direction = rectified_from_camera.rotation * ray->direction;
  const double along = (reference_m_ - origin.z()) / direction.z();
  if (!(along > 0) || !std::isfinite(along)) return std::nullopt;
  return (origin + along * direction).head<2>() / reference_m_;
}

std::optional<Eigen::Vector2d> PseudoRectification::pseudoFromRaw(Side side, const Eigen::Vector2d& raw,
                                                                  Channel channel) const {
  const std::optional<Eigen::Vector2d> on_plane = onReferencePlane(side, raw, channel);
  if (!on_plane) return std::nullopt;
  return principal_point_ + focal_px_ * *on_plane;
}

std::pair<cv::Mat, cv::Mat> PseudoRectification::remapTables(Side side, Channel channel) const {
  cv::Mat map_x(size_.height, size_.width, CV_32FC1), map_y(size_.height, size_.width, CV_32FC1);
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = 0; v < size_.height; ++v) {
    for (int u = 0; u < size_.width; ++u) {
      const std::optional<Eigen::Vector2d> raw = rawFromPseudo(side, Eigen::Vector2d(u, v), channel);
      // Within the outer pixel centres: beyond them the bilinear remap would
      // blend in black, and a dark rim is an edge the census would match.
      const bool seen = raw && raw->x() >= 0 && raw->y() >= 0 && raw->x() <= size_.width - 1 &&
                        raw->y() <= size_.height - 1;
      map_x.at<float>(v, u) = seen ? static_cast<float>(raw->x()) : -1.0f;
      map_y.at<float>(v, u) = seen ? static_cast<float>(raw->y()) : -1.0f;
    }
  }
  return {map_x, map_y};
}

}  // namespace hullmap
