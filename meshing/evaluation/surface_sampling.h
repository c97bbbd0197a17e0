// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "dataset/triangle_mesh.h"

namespace hullmap {

struct SurfaceSamples {
  std::vector<Eigen::Vector3f> points;
  std::vector<std::uint32_t> faces;  // the face each point lies on
};

// `count` points spread uniformly over the area of the faces where
// `use_face` is true (all faces if it is empty): a face is drawn with
// probability proportional to its area, then a point uniformly inside it
// (Turk 1990's square-root parametrisation). Deterministic for a seed.
SurfaceSamples sampleSurface(const TriangleMesh& mesh, const std::vector<bool>& use_face, size_t count,
                             std::uint64_t seed);

}  // namespace hullmap
