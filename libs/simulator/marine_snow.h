// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "camera/refractive_camera.h"
#include "simulator/scene.h"
#include "stereo/stereo_rig.h"

namespace hullmap {

// Marine snow: aggregates of detritus, plankton and mineral grains larger
// than 0.5 mm (the definition of Alldredge & Silver 1988), suspended in the
// water between the camera and the hull. Near the camera and lit by its
// lights, they appear as small bright specks, at different places in the
// left and the right image. Here they are spheres fixed in the world (they
// sink about a millimetre a second, nothing over a few frames) with
// diameters from 0.5 to 5 mm, their numbers falling with the square of the
// diameter (an assumed power law, of the kind particle counts show), laid
// out by a seed in cubic cells of 5 cm, each holding a Poisson number of them.
struct MarineSnow {
  double particles_per_m3 = 0;  // 0: clear water
  std::uint64_t seed = 0;
};

struct SnowParticle {
  Eigen::Vector3d centre;  // world frame
  double radius_m = 0;
  Eigen::Vector3f albedo;  // red, green, blue
};

// The particles in an axis-aligned box of the world, in the order of their cells.
std::vector<SnowParticle> snowParticlesIn(const MarineSnow& snow, const Eigen::Vector3d& low,
                                          const Eigen::Vector3d& high);

// The particles one camera image can show, binned by the pixels they may
// cover, so that a ray looks only at the few near its pixel. Particles
// within 5 cm of the port are left out: a lens focused on the hull blurs
// one there into a faint haze, where this renderer, which has no depth of
// field, would draw it as a sharp disc tens of pixels wide. Beyond 1.5 m
// (past the hull in every preset) even the largest spans only a pixel or two.
class SnowInView {
 public:
  // The camera at `open` and at `close` (world_from_camera) while its
  // shutter is open.
  SnowInView(const MarineSnow& snow, const RefractiveCamera& camera, const RigidTransform& open,
             const RigidTransform& close);

  // Whether any particle may cover pixel (u, v), a cheap test before firstHit.
  bool mayCover(int u, int v) const {
    const int bin = binOf(u, v);
    return bin_start_[bin] != bin_start_[bin + 1];
  }
  // The nearest particle that a ray of a sample of pixel (u, v) (world
  // frame, unit direction) meets closer than `before`, as a surface the
  // ray hits (its normal pointing out of the particle).
  std::optional<SurfaceSample> firstHit(int u, int v, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                              double before) const;
  std::size_t particleCount() const { return particles_.size(); }

 private:
  static constexpr int kBinPixels = 8;
  int binOf(int u, int v) const { return (v / kBinPixels) * bins_x_ + u / kBinPixels; }

  int bins_x_ = 0, bins_y_ = 0;
  std::vector<int> bin_start_;      // per bin, where its particles start in bin_particles_; one more at the end
  std::vector<int> bin_particles_;  // indices into particles_
  std::vector<SnowParticle> particles_;
};

}  // namespace hullmap
