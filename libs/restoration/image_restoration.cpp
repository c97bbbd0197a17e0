// SPDX-License-Identifier: GPL-3.0-or-later
#include "restoration/image_restoration.h"

#include <algorithm>
#include <cmath>

#include "camera/paraxial_viewpoint.h"
#include "core/error.h"
#include "restoration/channel_sampling.h"

namespace hullmap {
namespace {

}  // namespace

cv::Mat3b withoutChromaticAberration(const cv::Mat3b& raw, const CameraModel& camera, const cv::Mat3f& surface,
                                     long* corrected) {
  if (surface.size() != raw.size()) throw InputError("chromatic correction: the surface map is not the image's size");
  cv::Mat3b result = raw.clone();
  long count = 0;
#pragma omp parallel for schedule(dynamic, 4) reduction(+ : count)
  for (int v = 0; v < raw.rows; ++v) {
    for (int u = 0; u < raw.cols; ++u) {
      const cv::Vec3f& s = surface(v, u);
      if (!std::isfinite(s[0])) continue;
      const Eigen::Vector3d point(s[0], s[1], s[2]);
      cv::Vec3b restored = raw(v, u);
      bool whole = true;
      for (int bgr : {0, 2}) {  // green is the reference the surface was found with
        const std::optional<float> value = channelSeenAt(raw, camera, point, bgr);
        if (!value) {
          whole = false;
          break;
        }
        restored[bgr] = toByte(*value);
      }
      if (!whole) continue;
      result(v, u) = restored;
      ++count;
    }
  }
  if (corrected) *corrected = count;
  return result;
}

VirtualPinhole virtualPinholeOf(const RefractiveCamera& camera) {
  VirtualPinhole pinhole;
  pinhole.centre = paraxialViewpoint(camera).centre;
  pinhole.size = camera.imageSize();
  const Intrinsics& k = camera.lens().intrinsics();
  const double last[2] = {pinhole.size.width - 1.0, pinhole.size.height - 1.0};
  // How far the midpoints of the raw image's edges look off the axis
  // (x / z, y / z of their water rays, which is what the pinhole sees of
  // them far along), towards the lower and the upper end of each axis.
  double lower[2], upper[2];
  const Eigen::Vector2d midpoints[2][2] = {{{0, k.cy}, {last[0], k.cy}}, {{k.cx, 0}, {k.cx, last[1]}}};
  for (int axis = 0; axis < 2; ++axis) {
    for (int end = 0; end < 2; ++end) {
      const std::optional<Ray> ray = camera.backproject(midpoints[axis][end], Channel::kGreen);
      if (!ray || !(ray->direction.z() > 0)) throw InputError("virtual pinhole: the camera's image edges see no water");
      const double slope = ray->direction[axis] / ray->direction.z();
      (end == 0 ? lower : upper)[axis] = end == 0 ? -slope : slope;
    }
  }
  // The largest focal length that keeps both midpoints of each axis in the
  // image, and the principal point that centres them: the view loses
  // nothing at the middle of its edges, and its corners, which the lens'
  // distortion and the port pull in or push out, fare alike on every side
  // (the default rig's are pulled in: they leave the image's corners empty).
  pinhole.focal_px = std::min(last[0] / (lower[0] + upper[0]), last[1] / (lower[1] + upper[1]));
  if (!(pinhole.focal_px > 0 && std::isfinite(pinhole.focal_px))) {
    throw InputError("virtual pinhole: the camera's image edges do not lie either side of its axis");
  }
  for (int axis = 0; axis < 2; ++axis) {
    pinhole.principal_point[axis] = 0.5 * last[axis] + 0.5 * pinhole.focal_px * (lower[axis] - upper[axis]);
  }
  return pinhole;
}

cv::Mat4b distortionFreeImage(const cv::Mat3b& raw, const CameraModel& camera, const VirtualPinhole& pinhole,
                              const RigidTransform& world_from_camera, const MeshRayCaster& mesh) {
  cv::Mat4b result(pinhole.size.height, pinhole.size.width, cv::Vec4b(0, 0, 0, 0));
  const Eigen::Matrix3f rotation = world_from_camera.rotation.toRotationMatrix().cast<float>();
  const Eigen::Vector3f centre = pinhole.centre.cast<float>();
  const Eigen::Vector3f world_centre = rotation * centre + world_from_camera.translation.cast<float>();
#pragma omp parallel for schedule(dynamic, 4)
  for (int v = 0; v < result.rows; ++v) {
    for (int u = 0; u < result.cols; ++u) {
      const Eigen::Vector3f direction =
          Eigen::Vector3f(static_cast<float>((u - pinhole.principal_point.x()) / pinhole.focal_px),
                          static_cast<float>((v - pinhole.principal_point.y()) / pinhole.focal_px), 1)
              .normalized();
      const std::optional<MeshRayCaster::Hit> hit = mesh.firstHit(world_centre, rotation * direction);
      if (!hit) continue;
      const Eigen::Vector3d point = (centre + hit->distance * direction).cast<double>();
      cv::Vec4b pixel(0, 0, 0, 255);
      bool whole = true;
      for (int bgr = 0; bgr < 3 && whole; ++bgr) {
        const std::optional<float> value = channelSeenAt(raw, camera, point, bgr);
        whole = value.has_value();
        if (whole) pixel[bgr] = toByte(*value);
      }
      if (whole) result(v, u) = pixel;
    }
  }
  return result;
}

}  // namespace hullmap
