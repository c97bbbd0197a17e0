// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/mesh_ray_caster.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace hullmap {
namespace {

// Faces a leaf holds at most: fewer make a deeper tree with more boxes to
// test, more make more triangle tests at each leaf.
constexpr std::uint32_t kLeafFaces = 4;

// The ray's entry distance into the box [low, high], if it enters it
// before `limit`; `inverse` is 1 / direction per axis (infinite for an
// axis the ray runs across: the slabs then compare as they should).
std::optional<float> entersBox(const Eigen::Vector3f& origin, const Eigen::Vector3f& inverse,
                               const Eigen::Vector3f& low, const Eigen::Vector3f& high, float limit) {
  float near = 0, far = limit;
  for (int axis = 0; axis < 3; ++axis) {
    float t0 = (low[axis] - origin[axis]) * inverse[axis];
    float t1 = (high[axis] - origin[axis]) * inverse[axis];
    if (t0 > t1) std::swap(t0, t1);
    // NaN (0 * infinity, a ray in a box's face plane) counts as inside.
    near = t0 > near ? t0 : near;
    far = t1 < far ? t1 : far;
    if (near > far) return std::nullopt;
  }
  return near;
}

}  // namespace

MeshRayCaster::MeshRayCaster(const TriangleMesh& mesh) {
  triangles_.reserve(mesh.faces.size());
  std::vector<Eigen::Vector3f> centroids;
  centroids.reserve(mesh.faces.size());
  for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& [a, b, c] = mesh.faces[f];
    const Eigen::Vector3f& p = mesh.positions[a];
    triangles_.push_back({p, mesh.positions[b] - p, mesh.positions[c] - p, f});
    centroids.push_back((p + mesh.positions[b] + mesh.positions[c]) / 3);
  }
  if (triangles_.empty()) return;
  nodes_.reserve(2 * triangles_.size() / kLeafFaces + 1);
  build(centroids);
}

void MeshRayCaster::build(std::vector<Eigen::Vector3f>& centroids) {
  // Each node's box, then its children (placed side by side) or its faces;
  // from an explicit list of the nodes still to build rather than by
  // recursion, so that no mesh can overflow the call stack.
  struct Pending {
    std::uint32_t node, begin, end;
  };
  nodes_.emplace_back();
  std::vector<Pending> pending = {{0, 0, static_cast<std::uint32_t>(triangles_.size())}};
  while (!pending.empty()) {
    const Pending job = pending.back();
    pending.pop_back();
    Eigen::Vector3f low = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
    Eigen::Vector3f high = -low;
    Eigen::Vector3f centre_low = low, centre_high = high;
    for (std::uint32_t i = job.begin; i < job.end; ++i) {
      const Triangle& t = triangles_[i];
      for (const Eigen::Vector3f& corner : {t.corner, Eigen::Vector3f(t.corner + t.edge1), Eigen::Vector3f(t.corner + t.edge2)}) {
        low = low.cwiseMin(corner);
        high = high.cwiseMax(corner);
      }
      centre_low = centre_low.cwiseMin(centroids[i]);
      centre_high = centre_high.cwiseMax(centroids[i]);
    }
    nodes_[job.node].low = low;
    nodes_[job.node].high = high;
    if (job.end - job.begin <= kLeafFaces) {
      nodes_[job.node].first = job.begin;
      nodes_[job.node].count = job.end - job.begin;
      continue;
    }
    int axis = 0;
    (centre_high - centre_low).maxCoeff(&axis);
    const std::uint32_t middle = job.begin + (job.end - job.begin) / 2;
    // The faces sorted about the median centroid along the axis (ties by
    // face, so that the tree does not depend on the library's selection).
    std::vector<std::uint32_t> order(job.end - job.begin);
    std::iota(order.begin(), order.end(), job.begin);
    std::nth_element(order.begin(), order.begin() + (middle - job.begin), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return centroids[a][axis] < centroids[b][axis] ||
             (centroids[a][axis] == centroids[b][axis] && triangles_[a].face < triangles_[b].face);
    });
    std::vector<Triangle> triangles(order.size());
    std::vector<Eigen::Vector3f> centres(order.size());
    for (size_t i = 0; i < order.size(); ++i) {
      triangles[i] = triangles_[order[i]];
      centres[i] = centroids[order[i]];
    }
    std::copy(triangles.begin(), triangles.end(), triangles_.begin() + job.begin);
    std::copy(centres.begin(), centres.end(), centroids.begin() + job.begin);
    const auto children = static_cast<std::uint32_t>(nodes_.size());
    nodes_[job.node].first = children;
    nodes_.emplace_back();
    nodes_.emplace_back();
    pending.push_back({children, job.begin, middle});
    pending.push_back({children + 1, middle, job.end});
  }
}

std::optional<MeshRayCaster::Hit> MeshRayCaster::firstHit(const Eigen::Vector3f& origin,
                                                          const Eigen::Vector3f& direction, float max_distance) const {
  if (nodes_.empty()) return std::nullopt;
  const Eigen::Vector3f inverse = direction.cwiseInverse();
  std::optional<Hit> best;
  float limit = max_distance;
  // Nodes to visit, with the distance at which the ray enters them.
  std::pair<std::uint32_t, float> stack[64];
  int depth = 0;
  if (const std::optional<float> entry = entersBox(origin, inverse, nodes_[0].low, nodes_[0].high, limit)) {
    stack[depth++] = {0, *entry};
  }
  while (depth > 0) {
    const auto [index, entry] = stack[--depth];
    if (entry > limit) continue;  // a nearer hit was found since it was pushed
    const Node& node = nodes_[index];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        // Moller-Trumbore: barycentric (u, v) and distance t by Cramer's rule.
        const Triangle& t = triangles_[i];
        const Eigen::Vector3f p = direction.cross(t.edge2);
        const float determinant = t.edge1.dot(p);
        if (determinant == 0) continue;  // the ray runs in the face's plane
        const float inverse_determinant = 1 / determinant;
        const Eigen::Vector3f s = origin - t.corner;
        const float u = s.dot(p) * inverse_determinant;
        if (u < 0 || u > 1) continue;
        const Eigen::Vector3f q = s.cross(t.edge1);
        const float v = direction.dot(q) * inverse_determinant;
        if (v < 0 || u + v > 1) continue;
        const float distance = t.edge2.dot(q) * inverse_determinant;
        // Equal distances (a shared edge) go to the lower face, whatever the order of visit.
        if (distance > 0 && (distance < limit || (best && distance == limit && t.face < best->face))) {
          limit = distance;
          best = Hit{distance, t.face};
        }
      }
      continue;
    }
    // The nearer child is visited first: pushed last.
    const std::optional<float> a = entersBox(origin, inverse, nodes_[node.first].low, nodes_[node.first].high, limit);
    const std::optional<float> b =
        entersBox(origin, inverse, nodes_[node.first + 1].low, nodes_[node.first + 1].high, limit);
    if (a && b) {
      const bool a_first = *a <= *b;
      stack[depth++] = a_first ? std::make_pair(node.first + 1, *b) : std::make_pair(node.first, *a);
      stack[depth++] = a_first ? std::make_pair(node.first, *a) : std::make_pair(node.first + 1, *b);
    } else if (a) {
      stack[depth++] = {node.first, *a};
    } else if (b) {
      stack[depth++] = {node.first + 1, *b};
    }
  }
  return best;
}

}  // namespace hullmap
