// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <set>
#include <string>

#include "simulator/hull_appearance.h"
#include "simulator/hull_form.h"
#include "simulator/surface_atlas.h"

namespace hullmap {

// A rectangle of the hull in surface coordinates (x along the ship, s down
// the section), metres.
struct SurfacePatch {
  double x0 = 0, x1 = 0, s0 = 0, s1 = 0;
};

// The hull's part of the section a face lies on.
enum class HullPart : unsigned char { kSide = 0, kBilge = 1, kBottom = 2, kSeaChest = 3, kBilgeKeel = 4 };
HullPart hullPartAt(const HullForm& hull, const HullAppearance& appearance, double x, double s);

struct MeshSummary {
  long vertices = 0, faces = 0;
  std::set<int> regions;  // of the faces
};

// Writes the ground-truth surface over a patch (snapped outwards to the
// mesh grid, within the atlas) as a binary little-endian PLY. With a stride of one atlas
// cell it is exactly the atlas' triangulated relief that the images and
// depth maps were traced against (surface_atlas.h); a larger stride samples
// it every `stride_cells` cells, for areas too large to mesh whole. Every
// block of 8 x 8 mesh cells whose heights are all equal is merged into a
// few large triangles (a fan round its centre where a finer neighbour
// shares its edges, so that the mesh stays watertight); on the bilge only
// where the flat chord sags less than 10 um below the curved surface. Releases the
// atlas' tiles as it goes (SurfaceAtlas::beginFrame): call it between frames. Vertices: float x, y, z (world, metres). Faces: the vertex
// indices, uchar hull_part (HullPart), int region (HullAppearance::regionAt)
// and uchar level_of_fouling (0 to 5) of the face's centre. A bilge keel
// whose root lies in the patch is added as the five faces of its box that
// show, with the region of the hull at its root.
MeshSummary writeHullMeshPly(const HullForm& hull, const HullAppearance& appearance, SurfaceAtlas& atlas,
                             const SurfacePatch& patch, int stride_cells, const std::string& path);

}  // namespace hullmap
