// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "selection/potts_labelling.h"
#include "geometry/face_visibility.h"

namespace hullmap {

// No view: a face no view sees whole.
constexpr int kNoView = -1;

// Each face's view as a Markov random field over the mesh's faces (after
// Waechter et al. 2014, section 4): a face pays for a view 1 - its area
// there / its largest area in any view (0 for its best view; a view that
// sees it at twice the ground sample distance pays 3/4), and each edge
// between faces of different views pays `smoothness` (Potts), so that a
// face takes a somewhat coarser view where that spares seams. Solved by
// alpha expansion (potts_labelling.h) from each face's largest view (the
// finest ground sample distance at the squarest angle; ties to the earlier
// view), which smoothness 0 keeps. kNoView where no view sees a face.
struct PottsSelectionOptions {
  double smoothness = 0.1;
  int max_cycles = 5;
};
PottsSolution pottsViewPerFace(const TriangleMesh& mesh, const std::vector<std::vector<FaceView>>& visible,
                               const PottsSelectionOptions& options = {});

// Each face's view: the one whose camera is nearest the face's centroid,
// ties to the earlier view; kNoView where none sees it. The simplest rule
// a texturing tool uses, kept as the baseline `eval texture` measures
// against.
std::vector<int> nearestViewPerFace(const TriangleMesh& mesh, const std::vector<FrameView>& views,
                                    const std::vector<std::vector<FaceView>>& visible);

}  // namespace hullmap
