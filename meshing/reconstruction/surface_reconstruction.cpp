// SPDX-License-Identifier: GPL-3.0-or-later
#include "reconstruction/surface_reconstruction.h"

#include "reconstruction/point_smoothing.h"

namespace hullmap {

std::string methodName(ReconstructionMethod method) {
  switch (method) {
    case ReconstructionMethod::AdvancingFront: return "advancing-front";
    case ReconstructionMethod::ScaleSpace: return "scale-space";
  }
  return "";
}

std::vector<Eigen::Vector3f> smoothForReconstruction(const std::vector<Eigen::Vector3f>& points,
                                                     const ReconstructionOptions& options) {
  if (options.method == ReconstructionMethod::AdvancingFront) {
    return jetSmoothed(points, options.smooth_neighbours, options.smooth_max_residual_m);
  }
  return points;
}

std::vector<std::array<std::uint32_t, 3>> reconstructSurface(const std::vector<Eigen::Vector3f>& points,
                                                             const ReconstructionOptions& options) {
  switch (options.method) {
    case ReconstructionMethod::ScaleSpace: return scaleSpaceSurface(points, options.scale_space);
    case ReconstructionMethod::AdvancingFront: break;
  }
  return advancingFrontSurface(points, options.advancing_front);
}

}  // namespace hullmap
