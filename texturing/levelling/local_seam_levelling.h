// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "atlas/texture_atlas.h"

namespace hullmap {

struct LocalSeamLevellingOptions {
  int strip_px = 20;  // how far from a seam texels may change
};

struct LocalSeamLevellingSummary {
  long seam_texels = 0;     // texels held at their seam's colour
  long strip_texels = 0;    // texels solved for
  double mean_change = 0;   // grey levels, over the strip's texels and channels
};

// Local seam levelling after Waechter, Moehrle and Goesele 2014 (section
// 5, after Perez et al. 2003's Poisson image editing): what global
// levelling leaves of a seam's step is spread over a strip of
// `strip_px` texels along it. In each chart, the texels on a seam are held
// at the mean of the two charts' colours there; the strip's texels keep
// their own gradients (the Laplacian of the texture) as closely as those
// ends allow, the texels beyond the strip fixed as they are and the
// chart's other edges (the mesh's border, unseen faces) free. One sparse
// Cholesky solve a chart (Eigen), three channels at once; charts on every
// core; the atlas' padding round a chart follows its edge. Pages are
// changed in place.
LocalSeamLevellingSummary levelSeamsLocally(TexturedMesh& textured, const LocalSeamLevellingOptions& options = {});

}  // namespace hullmap
