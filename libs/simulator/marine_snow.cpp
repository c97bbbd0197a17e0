// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/marine_snow.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "simulator/procedural_noise.h"

namespace hullmap {
namespace {

constexpr double kCellM = 0.05;
constexpr double kSmallestDiameterM = 0.0005, kLargestDiameterM = 0.005;
constexpr double kClearOfPortM = 0.05;
constexpr double kFarthestM = 1.5;
constexpr int kMostPerCell = 8;

// A uniform value in [0, 1) for draw `index` of cell (i, j, k).
double cellValue(std::int64_t i, std::int64_t j, std::int64_t k, std::uint64_t key, std::uint64_t index) {
  const std::uint64_t h = mix64((key + index) ^ mix64(static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ULL ^
                                                    mix64(static_cast<std::uint64_t>(j) * 0x100000001b3ULL ^
                                                          mix64(static_cast<std::uint64_t>(k)))));
  return (h >> 11) * (1.0 / 9007199254740992.0);
}

// How many particles a cell holds: Poisson with `mean`, from one uniform draw.
int poissonCount(double mean, double uniform) {
  double probability = std::exp(-mean), cumulative = probability;
  int count = 0;
  while (uniform >= cumulative && count < kMostPerCell) {
    ++count;
    probability *= mean / count;
    cumulative += probability;
  }
  return count;
}

// A diameter whose numbers above d fall as d^-2 between the smallest and
// the largest, by inverting that distribution.
double diameterFrom(double uniform) {
  const double ratio = kSmallestDiameterM / kLargestDiameterM;
  return kSmallestDiameterM / std::sqrt(1 - uniform * (1 - ratio * ratio));
}

}  // namespace

std::vector<SnowParticle> snowParticlesIn(const MarineSnow& snow, const Eigen::Vector3d& low,
                                          const Eigen::Vector3d& high) {
  std::vector<SnowParticle> particles;
  if (!(snow.particles_per_m3 > 0)) return particles;
  const double mean = snow.particles_per_m3 * kCellM * kCellM * kCellM;
  const std::uint64_t key = mix64(snow.seed * 0x2545f4914f6cdd1dULL + 17);
  const Eigen::Array3d first = (low.array() / kCellM).floor(), last = (high.array() / kCellM).floor();
  for (auto i = static_cast<std::int64_t>(first.x()); i <= static_cast<std::int64_t>(last.x()); ++i) {
    for (auto j = static_cast<std::int64_t>(first.y()); j <= static_cast<std::int64_t>(last.y()); ++j) {
      for (auto k = static_cast<std::int64_t>(first.z()); k <= static_cast<std::int64_t>(last.z()); ++k) {
        const int count = poissonCount(mean, cellValue(i, j, k, key, 0));
        for (int n = 0; n < count; ++n) {
          auto draw = [&](int index) { return cellValue(i, j, k, key, 1 + 8 * n + index); };
          const Eigen::Vector3d centre = kCellM * Eigen::Vector3d(i + draw(0), j + draw(1), k + draw(2));
          if ((centre.array() < low.array()).any() || (centre.array() > high.array()).any()) continue;
          // Pale and a little brownish: organic flocs with mineral grains.
          const float brightness = static_cast<float>(0.45 + 0.35 * draw(4));
          particles.push_back({centre, 0.5 * diameterFrom(draw(3)),
                               Eigen::Vector3f(brightness, 0.96f * brightness, 0.88f * brightness)});
        }
      }
    }
  }
  return particles;
}

SnowInView::SnowInView(const MarineSnow& snow, const RefractiveCamera& camera, const RigidTransform& open,
                       const RigidTransform& close) {
  const ImageSize& size = camera.imageSize();
  bins_x_ = (size.width + kBinPixels - 1) / kBinPixels;
  bins_y_ = (size.height + kBinPixels - 1) / kBinPixels;
  bin_start_.assign(static_cast<size_t>(bins_x_) * bins_y_ + 1, 0);
  if (!(snow.particles_per_m3 > 0)) return;
  const bool moving = !open.translation.isApprox(close.translation, 0) || !open.rotation.isApprox(close.rotation, 0);
  const std::array<RigidTransform, 2> poses{open, close};
  const std::array<RigidTransform, 2> cameras_from_world{open.inverse(), close.inverse()};
  const int pose_count = moving ? 2 : 1;

  // The world box that the image's rays sweep out to the farthest range,
  // at both ends of the exposure, from a grid of them (the middle ones
  // reach farthest along the axis, the border ones farthest across it).
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = -low;
  constexpr int kSteps = 16;
  for (int row = 0; row <= kSteps; ++row) {
    for (int column = 0; column <= kSteps; ++column) {
      const Eigen::Vector2d pixel(-0.5 + column * (size.width / static_cast<double>(kSteps)),
                                  -0.5 + row * (size.height / static_cast<double>(kSteps)));
      const std::optional<Ray> ray = camera.backproject(pixel, Channel::kGreen);
      if (!ray) continue;
      for (int p = 0; p < pose_count; ++p) {
        for (const Eigen::Vector3d& point : {ray->origin, Eigen::Vector3d(ray->origin + kFarthestM * ray->direction)}) {
          const Eigen::Vector3d world = poses[p] * point;
          low = low.cwiseMin(world);
          high = high.cwiseMax(world);
        }
      }
    }
  }
  if (!(high.x() >= low.x())) return;
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(kLargestDiameterM);
  const std::vector<SnowParticle> candidates = snowParticlesIn(snow, low - margin, high + margin);

  // Each visible particle's box in the image: where its centre and its rim
  // project, in every channel (the port's chromatic aberration moves them
  // apart) and at both ends of the exposure, widened by a quarter of its
  // radius for the projection's curvature and by a pixel for the samples'
  // spread in their pixel.
  struct Footprint {
    int u0, u1, v0, v1;
  };
  std::vector<Footprint> footprints;
  const FlatPort& port = camera.port();
  for (const SnowParticle& particle : candidates) {
    double u0 = INFINITY, u1 = -INFINITY, v0 = INFINITY, v1 = -INFINITY;
    bool seen = true;
    for (int p = 0; p < pose_count && seen; ++p) {
      const Eigen::Vector3d centre = cameras_from_world[p] * particle.centre;
      if (port.normal.dot(centre) < port.distance_m + port.thickness_m + kClearOfPortM || centre.norm() > kFarthestM) {
        seen = false;
        break;
      }
      // Two directions across the line of sight, for the rim.
      const Eigen::Vector3d sight = centre.normalized();
      const Eigen::Vector3d across = sight.unitOrthogonal(), up = sight.cross(across);
      auto project = [&](const Eigen::Vector3d& point) { return camera.projectToImagePlane(point, Channel::kGreen); };
      const std::optional<Eigen::Vector2d> middle = project(centre);
      const std::optional<Eigen::Vector2d> side = project(centre + particle.radius_m * across);
      const std::optional<Eigen::Vector2d> top = project(centre + particle.radius_m * up);
      if (!middle || !side || !top) {
        seen = false;
        break;
      }
      const double reach = 1.25 * std::max((*side - *middle).norm(), (*top - *middle).norm()) + 1.0;
      for (Channel channel : kAllChannels) {
        const std::optional<Eigen::Vector2d> pixel = camera.projectToImagePlane(centre, channel);
        if (!pixel) continue;
        u0 = std::min(u0, pixel->x() - reach);
        u1 = std::max(u1, pixel->x() + reach);
        v0 = std::min(v0, pixel->y() - reach);
        v1 = std::max(v1, pixel->y() + reach);
      }
    }
    if (!seen || u1 < 0 || v1 < 0 || u0 > size.width - 1 || v0 > size.height - 1) continue;
    auto clampTo = [](double value, int last) {
      return static_cast<int>(std::clamp(std::round(value), 0.0, static_cast<double>(last)));
    };
    particles_.push_back(particle);
    footprints.push_back({clampTo(u0, size.width - 1), clampTo(u1, size.width - 1), clampTo(v0, size.height - 1),
                          clampTo(v1, size.height - 1)});
  }

  // The bins each footprint overlaps, counted, then filled.
  auto forBinsOf = [&](const Footprint& box, auto visit) {
    for (int by = box.v0 / kBinPixels; by <= box.v1 / kBinPixels; ++by) {
      for (int bx = box.u0 / kBinPixels; bx <= box.u1 / kBinPixels; ++bx) visit(by * bins_x_ + bx);
    }
  };
  for (const Footprint& box : footprints) forBinsOf(box, [&](int bin) { ++bin_start_[bin + 1]; });
  for (size_t bin = 1; bin < bin_start_.size(); ++bin) bin_start_[bin] += bin_start_[bin - 1];
  bin_particles_.resize(bin_start_.back());
  std::vector<int> filled(bin_start_.begin(), bin_start_.end() - 1);
  for (size_t n = 0; n < footprints.size(); ++n) {
    forBinsOf(footprints[n], [&](int bin) { bin_particles_[filled[bin]++] = static_cast<int>(n); });
  }
}

std::optional<SurfaceSample> SnowInView::firstHit(int u, int v, const Eigen::Vector3d& origin,
                                                    const Eigen::Vector3d& direction, double before) const {
  const int bin = binOf(u, v);
  const SnowParticle* nearest = nullptr;
  double nearest_distance = before;
  for (int n = bin_start_[bin]; n < bin_start_[bin + 1]; ++n) {
    // The ray meets the sphere where |origin + t direction - centre| = radius.
    const SnowParticle& particle = particles_[bin_particles_[n]];
    const Eigen::Vector3d to_origin = origin - particle.centre;
    const double half_b = to_origin.dot(direction);
    const double discriminant = half_b * half_b - (to_origin.squaredNorm() - particle.radius_m * particle.radius_m);
    if (discriminant < 0) continue;
    const double distance = -half_b - std::sqrt(discriminant);
    if (distance > 0 && distance < nearest_distance) {
      nearest = &particle;
      nearest_distance = distance;
    }
  }
  if (!nearest) return std::nullopt;
  const Eigen::Vector3d point = origin + nearest_distance * direction;
  return SurfaceSample{nearest_distance, point, (point - nearest->centre).normalized(), nearest->albedo};
}

}  // namespace hullmap
