// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <optional>

#include "simulator/bilge_keel.h"
#include "simulator/hull_appearance.h"
#include "simulator/hull_form.h"
#include "simulator/scene.h"
#include "simulator/surface_atlas.h"

namespace hullmap {

// The hull as the camera sees it: the moulded hull form displaced along its
// normal by the relief of the surface atlas (weld beads, fouling, the sea
// chest), with the atlas' colours, and the bilge keel if it has one. Rays
// are traced exactly against the atlas' triangulated relief and the keel's box.
class HullScene : public Scene {
 public:
  HullScene(const HullForm& hull, const HullAppearance& appearance);

  std::optional<SurfaceSample> intersect(const Eigen::Vector3d& origin,
                                         const Eigen::Vector3d& direction) const override;
  // The rays on the flat side and bottom, the most of them, side by side;
  // the others (near the bilge keel, onto the bilge, or off a flat part
  // into the relief of the bilge) one by one.
  LaneHits intersectLanes(const LaneVector3& origin, const LaneVector3& direction, LaneMask active) const override;
  // Builds the atlas tiles where the probes pass through the relief.
  void prepareFor(const std::vector<ProbeRay>& probes) const override;

  SurfaceAtlas& atlas() { return atlas_; }
  const SurfaceAtlas& atlas() const { return atlas_; }
  const std::optional<BilgeKeelGeometry>& bilgeKeel() const { return bilge_keel_; }

 private:
  std::optional<SurfaceSample> intersectRelief(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
  // The first crossing of the relief from parameter t, where the ray is
  // above it, on any part of the hull, the curved bilge too.
  std::optional<double> marchOverRelief(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t,
                                        double give_up) const;
  // What the ray sees where it meets the relief at parameter t, at s along the section.
  SurfaceSample reliefSample(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t, double s,
                             const SurfaceAtlas::Sample& surface) const;
  std::optional<SurfaceSample> intersectBilgeKeel(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

  HullForm hull_;
  const HullAppearance& appearance_;
  SurfaceAtlas atlas_;
  HullForm relief_top_;     // the surface just above the highest relief, where the search starts
  HullForm relief_bottom_;  // the surface just below the lowest relief
  std::optional<BilgeKeelGeometry> bilge_keel_;
};

}  // namespace hullmap
