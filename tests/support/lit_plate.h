// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <opencv2/core.hpp>
#include <optional>

#include "camera/refractive_camera.h"
#include "radiometry/lighting_model.h"
#include "restoration/channel_sampling.h"
#include "stereo/stereo_rig.h"

namespace hullmap::testing_support {

// A flat plate of [-half_width, half_width]^2 at world z = plate_z (its
// normal along z), painted with a smooth albedo (periods of 11 to 17 cm, so
// that a few pixels' mean is the albedo at their middle), and its image as
// a camera at world_from_camera forms it under a lighting model: each
// channel of each pixel shows, where that channel's own water ray meets the
// plate, albedo * gain(channel, camera, pixel, distance from the camera's
// centre, cosine of incidence), stored with the model's gamma. Off the
// plate the image is black.
inline double litPlateAlbedo(double x, double y, int bgr) {
  const double k = 2 * M_PI;
  return 0.22 + 0.08 * std::sin(k * x / 0.11 + bgr) * std::cos(k * y / 0.17 - 0.7 * bgr);
}

inline cv::Mat3b litPlateImage(const RefractiveCamera& camera, bool left, const RigidTransform& world_from_camera,
                               double plate_z, double half_width, const LightingModel& lighting) {
  const ImageSize& size = camera.imageSize();
  cv::Mat3b image(size.height, size.width, cv::Vec3b(0, 0, 0));
  const RigidTransform camera_from_world = world_from_camera.inverse();
  const Eigen::Vector3d normal = camera_from_world.rotation * Eigen::Vector3d::UnitZ();
  // Only the pixels round the plate's outline need tracing (the whole
  // image where some of the outline reaches no pixel).
  Eigen::Vector2d low(0, 0), high(size.width - 1, size.height - 1);
  {
    Eigen::Vector2d outline_low = Eigen::Vector2d::Constant(1e9), outline_high = -outline_low;
    bool whole_outline = true;
    for (int i = 0; i <= 100 && whole_outline; ++i) {
      const double s = half_width * (-1 + i / 50.0);
      for (const Eigen::Vector2d& xy : {Eigen::Vector2d(s, -half_width), Eigen::Vector2d(s, half_width),
                                        Eigen::Vector2d(-half_width, s), Eigen::Vector2d(half_width, s)}) {
        const std::optional<Eigen::Vector2d> pixel =
            camera.projectToImagePlane(camera_from_world * Eigen::Vector3d(xy.x(), xy.y(), plate_z), Channel::kGreen);
        if (!pixel) {
          whole_outline = false;
          break;
        }
        outline_low = outline_low.cwiseMin(*pixel);
        outline_high = outline_high.cwiseMax(*pixel);
      }
    }
    if (whole_outline) {  // a margin for the other channels' chromatic aberration
      low = low.cwiseMax(outline_low - Eigen::Vector2d::Constant(10));
      high = high.cwiseMin(outline_high + Eigen::Vector2d::Constant(10));
    }
  }
  const int u0 = static_cast<int>(std::floor(low.x())), u1 = static_cast<int>(std::ceil(high.x()));
  const int v0 = static_cast<int>(std::floor(low.y())), v1 = static_cast<int>(std::ceil(high.y()));
#pragma omp parallel for schedule(dynamic, 8)
  for (int v = v0; v <= v1; ++v) {
    for (int u = u0; u <= u1; ++u) {
      const Eigen::Vector2d pixel(u, v);
      for (int c = 0; c < 3; ++c) {
        const std::optional<Ray> ray = camera.backproject(pixel, channelOfBgr(c));
        if (!ray) continue;
        const Eigen::Vector3d origin = world_from_camera * ray->origin;
        const Eigen::Vector3d direction = world_from_camera.rotation * ray->direction;
        const double t = (plate_z - origin.z()) / direction.z();
        if (!(t > 0)) continue;
        const Eigen::Vector3d world = origin + t * direction;
        if (std::abs(world.x()) > half_width || std::abs(world.y()) > half_width) continue;
        const Eigen::Vector3d point = camera_from_world * world;
        const double distance = point.norm(), cos_incidence = std::abs(normal.dot(point)) / distance;
        const double linear = litPlateAlbedo(world.x(), world.y(), c) *
                              lighting.gain(c, left, pixel, size, distance, cos_incidence);
        image(v, u)[c] = static_cast<uchar>(storedValue(linear));
      }
    }
  }
  return image;
}

}  // namespace hullmap::testing_support
