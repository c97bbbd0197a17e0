// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "core/lanes.h"

namespace hullmap {

// What a ray sees where it first meets a surface of the simulated world.
struct SurfaceSample {
  double distance = 0;      // along the ray's unit direction
  Eigen::Vector3d point;    // world frame
  Eigen::Vector3d normal;   // unit shading normal, towards the ray's side
  Eigen::Vector3f albedo;   // diffuse reflectance per channel (red, green, blue), 0 to 1
};

// The world the renderer traces rays into: the hull with its relief, or a
// calibration board. Implementations are immutable while rendering or
// thread-safe, since rows are traced in parallel.
class Scene {
 public:
  virtual ~Scene() = default;
  // The first surface a ray meets, or nullopt; `direction` is a unit vector.
  virtual std::optional<SurfaceSample> intersect(const Eigen::Vector3d& origin,
                                                 const Eigen::Vector3d& direction) const = 0;

  // What rays side by side see (core/lanes.h): each lane as intersect() gives it
  // for that lane's ray, in `hit` where it met a surface.
  struct LaneHits {
    LaneMask hit;
    Lanes distance;
    LaneVector3 point, normal;
    std::array<Lanes, 3> albedo;  // red, green, blue
  };
  // intersect() for the lanes of `active`, side by side, for the
  // renderer. This default traces the lanes one by one; a scene that can
  // trace them together does so, with the same results.
  virtual LaneHits intersectLanes(const LaneVector3& origin, const LaneVector3& direction, LaneMask active) const;

  // A ray, as the renderer hands a sparse set of an image's rays to prepareFor.
  struct ProbeRay {
    Eigen::Vector3d origin, direction;  // world frame, unit direction
  };
  // Called before an image is traced, with rays spread over it. A scene that
  // builds its data lazily builds what those rays need here, on all threads
  // at once; otherwise threads tracing neighbouring rows would wait on each
  // other for the same data. Only a matter of speed: intersect() builds
  // whatever is still missing.
  virtual void prepareFor(const std::vector<ProbeRay>& probes) const { (void)probes; }

  // Puts one lane's result into `hits` (the renderer's marine snow too).
  static void writeLane(int lane, const std::optional<SurfaceSample>& sample, LaneHits& hits);
};

}  // namespace hullmap
