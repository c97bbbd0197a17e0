// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>

#include "camera/camera_model.h"
#include "camera/flat_port.h"
#include "camera/lens.h"
#include "camera/plane_of_incidence.h"
#include "core/lanes.h"

namespace hullmap {

// The exact model of an in-air lens behind a thick flat port, looking into
// water. Back projection is closed form (Snell's law at both surfaces);
// forward projection solves the one unknown of the plane of incidence
// (plane_of_incidence.h), the ray's slope in air, from a tabulated first
// guess, to ~1e-15 relative.
class RefractiveCamera : public CameraModel {
 public:
  // Throws InputError naming the problem when the port or media are impossible.
  RefractiveCamera(Lens lens, FlatPort port, Media media);

  std::string name() const override { return "refractive"; }
  const ImageSize& imageSize() const override { return lens_.imageSize(); }
  const Lens& lens() const { return lens_; }
  const FlatPort& port() const { return port_; }
  const Media& media() const { return media_; }

  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& point,
                                         Channel channel) const override;
  std::optional<ProjectionWithJacobian> projectWithJacobian(
      const Eigen::Vector3d& point, Channel channel,
      ImageBounds bounds = ImageBounds::kInside) const override;
  // Where the point lands on the image plane, inside the image or not (an
  // analysis of the image's border needs both colours even where one falls
  // just outside); nullopt where no ray reaches it.
  std::optional<Eigen::Vector2d> projectToImagePlane(const Eigen::Vector3d& point,
                                                     Channel channel) const;
  std::optional<Ray> backproject(const Eigen::Vector2d& pixel, Channel channel) const override;
  // The ray in water that a given unit direction in air (camera frame, as
  // Lens::backprojectToDirection gives it) becomes through the port: the
  // second half of backproject, for callers that trace one pixel's air ray
  // at several wavelengths and undistort it only once.
  std::optional<Ray> rayThroughPort(const Eigen::Vector3d& in_air, Channel channel) const;
  // rayThroughPort for several air directions at once, one per lane
  // (core/lanes.h), for a renderer that traces rays side by side: the lanes
  // where a ray exists,
  // and each one's origin and unit direction, as rayThroughPort gives them.
  LaneMask raysThroughPort(const LaneVector3& in_air, Channel channel, LaneVector3& origin,
                           LaneVector3& direction) const;

  // Parameter blocks, as projectGeneric takes them.
  // port: normal x y z, distance, thickness; indices: air, port, water;
  // intrinsics: fx fy cx cy; distortion: the 8 coefficients of the lens model.
  const std::array<double, 5>& portBlock() const { return port_block_; }
  const std::array<double, 3>& indicesBlock(Channel channel) const {
    return indices_blocks_[channel];
  }
  const AirSlopeTable& airSlopeTable(Channel channel) const { return tables_[channel]; }

  // The whole projection for any scalar type, so that Ceres can
  // differentiate it with respect to the point, the port, the indices and the
  // intrinsics. `table` may be null. Checks the image bounds of `lens`
  // unless told otherwise.
  template <typename T>
  static bool projectGeneric(const Lens& lens, double aperture_diameter,
                             const AirSlopeTable* table, const T* point, const T* port,
                             const T* indices, const T* intrinsics, const T* distortion,
                             T* pixel, ImageBounds bounds = ImageBounds::kInside) {
    T direction[3];
    if (!airDirectionThroughPort(point, port, indices, aperture_diameter, table, direction)) {
      return false;
    }
    if (!projectDirectionThroughLens(lens.distortion().model, intrinsics, distortion,
                                     lens.validityLimit(), direction, pixel)) {
      return false;
    }
    return bounds == ImageBounds::kUnbounded ||
           lens.imageSize().contains(scalarPart(pixel[0]), scalarPart(pixel[1]));
  }

 private:
  Lens lens_;
  FlatPort port_;
  Media media_;
  std::array<double, 5> port_block_;
  PerChannel<std::array<double, 3>> indices_blocks_;
  PerChannel<AirSlopeTable> tables_;
};

}  // namespace hullmap
