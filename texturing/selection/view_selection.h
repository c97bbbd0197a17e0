// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <vector>

#include "visibility/face_visibility.h"

namespace hullmap {

// No view: a face no view sees whole.
constexpr int kNoView = -1;

// Each face's view: the one in which it is largest (the finest ground
// sample distance at the squarest angle), ties to the earlier view; kNoView
// where none sees it. Neighbouring faces may so come from different views,
// and each such edge is a seam.
std::vector<int> largestViewPerFace(const std::vector<std::vector<FaceView>>& visible);

// Each face's view: the one whose camera is nearest the face's centroid,
// ties to the earlier view; kNoView where none sees it. The simplest rule
// a texturing tool uses, kept as the baseline `eval texture` measures
// against.
std::vector<int> nearestViewPerFace(const TriangleMesh& mesh, const std::vector<TextureView>& views,
                                    const std::vector<std::vector<FaceView>>& visible);

}  // namespace hullmap
