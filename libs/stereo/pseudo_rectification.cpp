// SPDX-License-Identifier: GPL-3.0-or-later
#include "stereo/pseudo_rectification.h"

#include <cmath>

#include "camera/paraxial_viewpoint.h"
#include "core/error.h"

namespace hullmap {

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
  const ParaxialViewpoint left = paraxialViewpoint(rig.left), right = paraxialViewpoint(rig.right);
  left_centre_ = left.centre;
  right_centre_ = right.centre;
  focal_px_ = 0.5 * (left.focal_px + right.focal_px);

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
