// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "atlas/welded_model.h"

namespace hullmap {

// How visible a texture's seams are: the mean colour step across them
// against the mean step between neighbouring texels inside charts (the
// image's own detail and noise). A seam is an edge of the mesh whose two
// faces lie in different charts (their texture coordinates there differ).
struct ColourSteps {
  double seam_step = 0;      // grey levels, the mean over channels and samples
  double interior_step = 0;  // grey levels, the mean over channels and texel pairs
  long seam_samples = 0, interior_pairs = 0;
};

// Along each seam, one sample per texel of its length (in the face whose
// texture has the more): the colour half a texel inside one face against
// the colour half a texel inside the other at the same point of the edge,
// so that the two lie about a texel apart, as neighbouring texels do.
// Inside charts, each texel whose centre lies in a face against its right
// and lower neighbours where theirs do too.
ColourSteps colourSteps(const TexturedMesh& model, const WeldedModel& welded);

}  // namespace hullmap
