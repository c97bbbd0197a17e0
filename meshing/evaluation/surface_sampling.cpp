// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/surface_sampling.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace hullmap {

SurfaceSamples sampleSurface(const TriangleMesh& mesh, const std::vector<bool>& use_face, size_t count,
                             std::uint64_t seed) {
  const std::vector<double> areas = mesh.faceAreas();
  std::vector<double> cumulative(areas.size());
  double total = 0;
  for (size_t f = 0; f < areas.size(); ++f) {
    if (use_face.empty() || use_face[f]) total += areas[f];
    cumulative[f] = total;
  }
  SurfaceSamples samples;
  if (!(total > 0)) return samples;
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  samples.points.reserve(count);
  samples.faces.reserve(count);
  for (size_t i = 0; i < count; ++i) {
    const double where = uniform(random) * total;
    const size_t f = std::min<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), where) - cumulative.begin(),
                                      areas.size() - 1);
    const double r1 = std::sqrt(uniform(random)), r2 = uniform(random);
    const Eigen::Vector3d a = mesh.positions[mesh.faces[f][0]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[mesh.faces[f][1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[mesh.faces[f][2]].cast<double>();
    samples.points.push_back(((1 - r1) * a + r1 * (1 - r2) * b + r1 * r2 * c).cast<float>());
    samples.faces.push_back(static_cast<std::uint32_t>(f));
  }
  return samples;
}

}  // namespace hullmap
