// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include "atlas/texture_atlas.h"

namespace hullmap {

struct SeamLevellingOptions {
  // Weights of the energy's terms, against 1 for each seam's colour step:
  // how strongly neighbouring vertices of a chart keep alike offsets, and
  // how strongly every offset is held to zero (which fixes the one free
  // offset a chart would otherwise have, and leaves charts with no seam
  // as they are).
  double smoothness = 0.1;
  double tikhonov = 0.001;
};

struct SeamLevellingSummary {
  size_t unknowns = 0;       // chart vertices: one offset per colour channel each
  size_t seam_vertices = 0;  // chart vertices on a seam
  int iterations = 0;        // conjugate gradients', the most of the three channels'
  bool converged = true;     // every channel to the relative tolerance 1e-6 (else its offsets are the last iterate's)
  double mean_offset = 0;    // grey levels, the mean absolute offset over chart vertices and channels
};

// Global seam levelling after Waechter, Moehrle and Goesele 2014 ("Let
// there be color!", section 5): every chart vertex gets one colour offset
// per channel, found by sparse least squares (Eigen's conjugate
// gradients): across each seam, a vertex's colour plus its offset in one
// chart equals its colour plus its offset in the other, while the
// offsets of a chart's neighbouring vertices stay alike. A vertex's
// colour in a chart is the mean of that chart's texels along its seams,
// up to their middles (more robust than the one texel under it). Each
// texel then gets its face's offsets interpolated at its barycentric
// coordinates, so the colours of a chart change smoothly towards its
// seams, where they meet their neighbours' (the atlas' padding round a
// chart with it). Pages are changed in place.
SeamLevellingSummary levelSeams(TexturedMesh& textured, const SeamLevellingOptions& options = {});

}  // namespace hullmap
