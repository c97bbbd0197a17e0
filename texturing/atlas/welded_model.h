// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "atlas/texture_atlas.h"

namespace hullmap {

// A textured model's faces as one mesh again: the atlas repeats a vertex
// in every chart it belongs to, and the mesh shares it once more.
struct WeldedModel {
  TriangleMesh mesh;                      // the pages' faces, page after page, then the untextured ones
  std::vector<int> page;                  // per face: its page, or kUntextured
  std::vector<std::uint32_t> face_in_page;  // per face: its index among its page's (or the untextured) faces
  static constexpr int kUntextured = -1;
};

// Vertices are one where their positions are equal to the bit: the atlas
// copies a vertex's position, so the copies are equal, and distinct
// vertices of a mesh have distinct positions.
WeldedModel weldModel(const TexturedMesh& model);

// An edge of the mesh whose two textured faces lie in different charts
// (their texture coordinates there differ): each side's face (in
// welded.mesh) and that face's corners at the edge's two ends, the lower
// welded vertex first on both sides.
struct SeamEdge {
  struct Side {
    std::uint32_t face;
    int start, end;  // corners 0 to 2
  };
  Side one, other;
};
std::vector<SeamEdge> seamEdges(const TexturedMesh& model, const WeldedModel& welded);

// The point half a texel inside a face from `on_edge`, a point of its edge
// along `along`, towards its third corner `opposite` (all in texels of
// its page); nullopt for an edge of no length.
std::optional<Eigen::Vector2d> halfATexelInside(const Eigen::Vector2d& on_edge, const Eigen::Vector2d& along,
                                                const Eigen::Vector2d& opposite);

// The texture coordinates of a welded face's corner.
const Eigen::Vector2f& cornerUv(const TexturedMesh& model, const WeldedModel& welded, std::uint32_t face, int corner);

}  // namespace hullmap
