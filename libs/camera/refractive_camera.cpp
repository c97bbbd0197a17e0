// SPDX-License-Identifier: GPL-3.0-or-later
#include "camera/refractive_camera.h"

#include <ceres/jet.h>

#include "camera/snell.h"
#include "core/error.h"

namespace hullmap {

RefractiveCamera::RefractiveCamera(Lens lens, FlatPort port, Media media)
    : lens_(std::move(lens)), port_(std::move(port)), media_(media) {
  if (const std::string problem = port_.problem(); !problem.empty()) {
    throw InputError("flat port: " + problem);
  }
  port_block_ = {port_.normal.x(), port_.normal.y(), port_.normal.z(), port_.distance_m,
                 port_.thickness_m};
  for (Channel channel : kAllChannels) {
    if (const std::string problem = media_[channel].problem(); !problem.empty()) {
      throw InputError(std::string("media (") + channelName(channel) + "): " + problem);
    }
    const RefractiveIndices& n = media_[channel];
    indices_blocks_[channel] = {n.air, n.port, n.water};
    tables_[channel] = AirSlopeTable(
        PortLayers{port_.distance_m, port_.thickness_m, n.air, n.port, n.water}, port_.diameter_m);
  }
}

std::optional<Eigen::Vector2d> RefractiveCamera::project(const Eigen::Vector3d& point,
                                                         Channel channel) const {
  if (!point.allFinite()) return std::nullopt;
  Eigen::Vector2d pixel;
  if (!projectGeneric(lens_, port_.diameter_m, &tables_[channel], point.data(),
                      port_block_.data(), indices_blocks_[channel].data(), lens_.intrinsicsBlock().data(),
                      lens_.distortion().coefficients.data(), pixel.data())) {
    return std::nullopt;
  }
  return pixel;
}

std::optional<Eigen::Vector2d> RefractiveCamera::projectToImagePlane(const Eigen::Vector3d& point,
                                                                     Channel channel) const {
  if (!point.allFinite()) return std::nullopt;
  Eigen::Vector2d pixel;
  if (!projectGeneric(lens_, port_.diameter_m, &tables_[channel], point.data(),
                      port_block_.data(), indices_blocks_[channel].data(),
                      lens_.intrinsicsBlock().data(), lens_.distortion().coefficients.data(),
                      pixel.data(), ImageBounds::kUnbounded)) {
    return std::nullopt;
  }
  return pixel;
}

std::optional<ProjectionWithJacobian> RefractiveCamera::projectWithJacobian(
    const Eigen::Vector3d& point, Channel channel, ImageBounds bounds) const {
  if (!point.allFinite()) return std::nullopt;
  using Jet3 = ceres::Jet<double, 3>;
  const Jet3 point_jet[3] = {Jet3(point.x(), 0), Jet3(point.y(), 1), Jet3(point.z(), 2)};
  auto toJets = [](const auto& values) {
    std::array<Jet3, std::tuple_size_v<std::decay_t<decltype(values)>>> jets;
    for (size_t i = 0; i < values.size(); ++i) jets[i] = Jet3(values[i]);
    return jets;
  };
  const auto port = toJets(portBlock());
  const auto indices = toJets(indicesBlock(channel));
  const auto intrinsics = toJets(lens_.intrinsicsBlock());
  const auto distortion = toJets(lens_.distortion().coefficients);
  Jet3 pixel[2];
  if (!projectGeneric(lens_, port_.diameter_m, &tables_[channel], point_jet, port.data(),
                      indices.data(), intrinsics.data(), distortion.data(), pixel, bounds)) {
    return std::nullopt;
  }
  ProjectionWithJacobian result;
  result.pixel = Eigen::Vector2d(pixel[0].a, pixel[1].a);
  result.d_pixel_d_point.row(0) = pixel[0].v.transpose();
  result.d_pixel_d_point.row(1) = pixel[1].v.transpose();
  if (!result.d_pixel_d_point.allFinite()) return std::nullopt;
  return result;
}

std::optional<Ray> RefractiveCamera::backproject(const Eigen::Vector2d& pixel,
                                                 Channel channel) const {
  if (!pixel.allFinite() || !lens_.imageSize().contains(pixel.x(), pixel.y())) return std::nullopt;
  const std::optional<Eigen::Vector3d> in_air = lens_.backprojectToDirection(pixel);
  if (!in_air) return std::nullopt;
  return rayThroughPort(*in_air, channel);
}

std::optional<Ray> RefractiveCamera::rayThroughPort(const Eigen::Vector3d& in_air, Channel channel) const {
  const Eigen::Vector3d& n = port_.normal;
  const double cos_air = n.dot(in_air);
  if (!(cos_air > 0)) return std::nullopt;  // the ray never reaches the port

  const RefractiveIndices& index = media_[channel];
  const Eigen::Vector3d inner_hit = in_air * (port_.distance_m / cos_air);
  const std::optional<Eigen::Vector3d> in_port = refract(in_air, n, index.air / index.port);
  if (!in_port) return std::nullopt;
  const Eigen::Vector3d outer_hit = inner_hit + *in_port * (port_.thickness_m / n.dot(*in_port));
  const std::optional<Eigen::Vector3d> in_water = refract(*in_port, n, index.port / index.water);
  if (!in_water) return std::nullopt;

  const double exit_radius = (outer_hit - n * n.dot(outer_hit)).norm();
  if (!(exit_radius <= 0.5 * port_.diameter_m)) return std::nullopt;
  return Ray{outer_hit, in_water->normalized()};
}

LaneMask RefractiveCamera::raysThroughPort(const LaneVector3& in_air, Channel channel, LaneVector3& origin,
                                           LaneVector3& direction) const {
  const LaneVector3 n{broadcast(port_.normal.x()), broadcast(port_.normal.y()), broadcast(port_.normal.z())};
  // Snell's law as in snell.h, lane by lane; a lane with no real root is
  // dropped from the mask (its square root is of zero, not of a negative).
  LaneMask valid{};
  auto refract = [&](const LaneVector3& incident, double ratio) {
    const Lanes c = n.dot(incident);
    const Lanes radicand = 1.0 - ratio * ratio * (1.0 - c * c);
    valid &= radicand >= 0;
    const Lanes root = sqrtLanes(lanesMax(radicand, broadcast(0)));
    return incident * broadcast(ratio) + n * (root - ratio * c);
  };
  const RefractiveIndices& index = media_[channel];
  const Lanes cos_air = n.dot(in_air);
  valid = cos_air > 0;  // the rays that reach the port
  const LaneVector3 inner_hit = in_air * (port_.distance_m / cos_air);
  const LaneVector3 in_port = refract(in_air, index.air / index.port);
  const LaneVector3 outer_hit = inner_hit + in_port * (port_.thickness_m / n.dot(in_port));
  const LaneVector3 in_water = refract(in_port, index.port / index.water);
  const LaneVector3 off_axis = outer_hit - n * n.dot(outer_hit);
  const Lanes exit_radius = sqrtLanes(off_axis.dot(off_axis));
  valid &= exit_radius <= 0.5 * port_.diameter_m;
  origin = outer_hit;
  direction = in_water * (1.0 / sqrtLanes(in_water.dot(in_water)));
  return valid;
}

}  // namespace hullmap
