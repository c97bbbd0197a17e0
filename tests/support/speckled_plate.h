// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>

#include "camera/pixel_rays.h"
#include "stereo/stereo_rig.h"

namespace hullmap::testing_support {

// A flat plate at world z = `plate_z_m` (the world's z towards it),
// painted with value noise of several scales (1 to 16 mm), so that corners
// are everywhere and no two windows look alike; and its images as a rig's
// cameras see it through their exact water rays, in grey (the same value in
// every channel, each channel sampled where the green ray meets the plate:
// a test of geometry, not of colour).
class SpeckledPlate {
 public:
  explicit SpeckledPlate(double plate_z_m) : plate_z_m_(plate_z_m) {}

  double z() const { return plate_z_m_; }

  // Brightness 0-255 at plate coordinates (x, y), metres.
  float paint(double x, double y) const {
    double value = 0, weight = 0, cell = 0.016;
    for (int octave = 0; octave < 5; ++octave, cell /= 2) {
      value += cell * noise(x / cell, y / cell, octave);
      weight += cell;
    }
    return static_cast<float>(128 + 110 * (value / weight - 0.5) * 2);
  }

  // The image of camera `rays` placed by world_from_camera.
  cv::Mat3b image(const PixelRays& rays, const RigidTransform& world_from_camera) const {
    cv::Mat3b picture(rays.height(), rays.width(), cv::Vec3b(0, 0, 0));
#pragma omp parallel for schedule(static)
    for (int v = 0; v < rays.height(); ++v) {
      for (int u = 0; u < rays.width(); ++u) {
        const std::optional<PixelRays::FloatRay> ray = rays.ray(u, v);
        if (!ray) continue;
        const Eigen::Vector3d origin = world_from_camera * ray->origin.cast<double>();
        const Eigen::Vector3d direction = world_from_camera.rotation * ray->direction.cast<double>();
        const double along = (plate_z_m_ - origin.z()) / direction.z();
        if (!(along > 0)) continue;
        const Eigen::Vector3d hit = origin + along * direction;
        const auto value = cv::saturate_cast<uchar>(paint(hit.x(), hit.y()));
        picture(v, u) = cv::Vec3b(value, value, value);
      }
    }
    return picture;
  }

  // The same in colour as the port's dispersion makes it: each channel of
  // each pixel shows the paint where that channel's own water ray meets the
  // plate (the rays of the red, green and blue channels of one camera), so
  // that red and blue fringe about green more the farther out in the view.
  cv::Mat3b colourImage(const PixelRays& red, const PixelRays& green, const PixelRays& blue,
                        const RigidTransform& world_from_camera) const {
    cv::Mat3b picture(green.height(), green.width(), cv::Vec3b(0, 0, 0));
    const PixelRays* bgr[3] = {&blue, &green, &red};
#pragma omp parallel for schedule(static)
    for (int v = 0; v < green.height(); ++v) {
      for (int u = 0; u < green.width(); ++u) {
        for (int c = 0; c < 3; ++c) {
          const std::optional<PixelRays::FloatRay> ray = bgr[c]->ray(u, v);
          if (!ray) continue;
          const Eigen::Vector3d origin = world_from_camera * ray->origin.cast<double>();
          const Eigen::Vector3d direction = world_from_camera.rotation * ray->direction.cast<double>();
          const double along = (plate_z_m_ - origin.z()) / direction.z();
          if (along > 0) picture(v, u)[c] = cv::saturate_cast<uchar>(paint(origin.x() + along * direction.x(),
                                                                              origin.y() + along * direction.y()));
        }
      }
    }
    return picture;
  }

  // Where a camera-frame ray of the camera at world_from_camera meets the plate.
  Eigen::Vector3d hit(const Ray& ray, const RigidTransform& world_from_camera) const {
    const Eigen::Vector3d origin = world_from_camera * ray.origin;
    const Eigen::Vector3d direction = world_from_camera.rotation * ray.direction;
    return origin + (plate_z_m_ - origin.z()) / direction.z() * direction;
  }

 private:
  // Smoothly interpolated hashed values on a unit grid, 0 to 1.
  static double noise(double x, double y, int octave) {
    const double fx = std::floor(x), fy = std::floor(y);
    const double tx = x - fx, ty = y - fy;
    const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
    auto at = [&](double i, double j) { return hash(static_cast<std::int64_t>(i), static_cast<std::int64_t>(j), octave); };
    const double top = at(fx, fy) + sx * (at(fx + 1, fy) - at(fx, fy));
    const double bottom = at(fx, fy + 1) + sx * (at(fx + 1, fy + 1) - at(fx, fy + 1));
    return top + sy * (bottom - top);
  }
  static double hash(std::int64_t i, std::int64_t j, int octave) {
    std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull ^
                      static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full ^ static_cast<std::uint64_t>(octave) * 0x165667B19E3779F9ull;
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ull;
    h ^= h >> 29;
    return static_cast<double>(h >> 11) / static_cast<double>(1ull << 53);
  }

  double plate_z_m_;
};

}  // namespace hullmap::testing_support
