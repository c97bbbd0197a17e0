// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <vector>

#include "dataset/triangle_mesh.h"

namespace hullmap {

// Tanks and Temples' surface measures (Knapitsch et al., SIGGRAPH 2017):
// both surfaces sampled uniformly, distances taken both ways.
constexpr std::array<double, 3> kEvaluationThresholdsM = {0.001, 0.002, 0.005};

struct RecallFigures {
  double completeness_mean_m = 0, completeness_median_m = 0;  // truth to estimate
  std::array<double, 3> recall{};  // share of the truth's samples within each threshold
  std::array<double, 3> f_score{};
  double area_m2 = 0;              // of the truth measured against
};

struct MeshEvaluation {
  double accuracy_mean_m = 0, accuracy_median_m = 0;  // estimate to truth
  std::array<double, 3> precision{};
  RecallFigures uncropped;           // against the whole truth
  RecallFigures cropped;             // against the truth's evaluation region (as uncropped without one)
  std::vector<float> face_error_m;   // each estimated face's mean distance to the truth (NaN: no sample)
  size_t estimate_samples = 0, truth_samples = 0;
};

struct MeshEvaluationOptions {
  size_t samples = 2000000;         // on each surface
  std::uint64_t seed = 1;
};

// `estimate` with faces is sampled over its area; without (a fused cloud)
// its points are the samples. `truth_region` marks the faces of the truth's
// evaluation region (empty: all of it). Precision is measured against the
// whole truth, recall both against the whole and against the region.
MeshEvaluation evaluateMesh(const TriangleMesh& truth, const std::vector<bool>& truth_region,
                            const TriangleMesh& estimate, const MeshEvaluationOptions& options);

}  // namespace hullmap
