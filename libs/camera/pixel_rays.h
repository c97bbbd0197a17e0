// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "camera/camera_model.h"

namespace hullmap {

// Every pixel's ray in water, back-projected once through the exact model,
// so that fusion can place millions of depth pixels without solving Snell's
// law again for each (a dive's frames share one table while their water
// stays the same). Single precision: at 3 m a float direction errs by
// under 1 um.
class PixelRays {
 public:
  PixelRays(const CameraModel& camera, Channel channel);

  int width() const { return width_; }
  int height() const { return height_; }
  // The point of pixel (u, v)'s ray at camera-frame depth z; nullopt where
  // the pixel sees no water or its ray does not reach z.
  std::optional<Eigen::Vector3f> pointAtDepth(int u, int v, float z) const;
  // Pixel (u, v)'s ray: where it leaves the port, and its unit direction;
  // nullopt where the pixel sees no water.
  struct FloatRay {
    Eigen::Vector3f origin, direction;
  };
  std::optional<FloatRay> ray(int u, int v) const;

 private:
  int width_, height_;
  std::vector<Eigen::Vector3f> origins_, directions_;  // direction z 0: no ray
};

}  // namespace hullmap
