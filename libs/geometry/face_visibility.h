// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>
#include <vector>

#include "dataset/triangle_mesh.h"
#include "geometry/mesh_ray_caster.h"
#include "geometry/frame_views.h"

namespace hullmap {

// A view that sees a face whole, and how well: the face's area in the
// view's image, px^2 (its green projection's), which grows as the
// ground sample distance shrinks and as the view faces the face squarely.
struct FaceView {
  std::uint32_t view = 0;
  float projected_area_px2 = 0;
};

struct FaceVisibilityOptions {
  double max_angle_rad = 75.0 * 3.14159265358979323846 / 180.0;  // between the face's normal and the view
  double occlusion_tolerance_m = 0.001;  // a ray may end this far before the face and still see it
};

// For every face, the views that see it, in view order. A view sees a face
// where its angle to the face's normal is at most max_angle_rad (either
// side: a mesh's faces may be wound either way) and none of four points
// of the face (its centroid, and a point towards each corner, 2/3 of the
// way from the centroid) is hidden: each projected through the exact
// model, the water ray of its pixel cast against the mesh, that ray must
// meet this face, or meet the mesh within occlusion_tolerance_m of the
// point. (Its three corners alone would call a face seen whose middle is
// hidden behind a barnacle, and a face whose corners are each just
// hidden by its neighbours unseen.) On every core.
std::vector<std::vector<FaceView>> visibleViews(const TriangleMesh& mesh, const MeshRayCaster& caster,
                                                const std::vector<FrameView>& views,
                                                const FaceVisibilityOptions& options = {});

}  // namespace hullmap
