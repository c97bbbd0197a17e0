// SPDX-License-Identifier: GPL-3.0-or-later
#include "evaluation/mesh_evaluation.h"

#include <algorithm>
#include <cmath>

#include "core/robust_statistics.h"
#include "evaluation/surface_distance.h"
#include "evaluation/surface_sampling.h"

namespace hullmap {
namespace {

double mean(const std::vector<float>& values) {
  double sum = 0;
  for (float value : values) sum += value;
  return values.empty() ? 0 : sum / values.size();
}

double shareWithin(const std::vector<float>& distances, double threshold) {
  if (distances.empty()) return 0;
  return static_cast<double>(std::count_if(distances.begin(), distances.end(),
                                           [&](float d) { return d < threshold; })) /
         distances.size();
}

double fScore(double precision, double recall) {
  return precision + recall > 0 ? 2 * precision * recall / (precision + recall) : 0;
}

RecallFigures recallOf(const TriangleMesh& truth, const std::vector<bool>& region, const SurfaceDistance& to_estimate,
                       const std::array<double, 3>& precision, const MeshEvaluationOptions& options, size_t* samples) {
  RecallFigures figures;
  const SurfaceSamples truth_samples = sampleSurface(truth, region, options.samples, options.seed + 1);
  *samples = truth_samples.points.size();
  const std::vector<float> distances = to_estimate.distances(truth_samples.points);
  figures.completeness_mean_m = mean(distances);
  figures.completeness_median_m = distances.empty() ? 0.0 : median(distances);
  for (size_t t = 0; t < kEvaluationThresholdsM.size(); ++t) {
    figures.recall[t] = shareWithin(distances, kEvaluationThresholdsM[t]);
    figures.f_score[t] = fScore(precision[t], figures.recall[t]);
  }
  const std::vector<double> areas = truth.faceAreas();
  for (size_t f = 0; f < areas.size(); ++f) {
    if (region.empty() || region[f]) figures.area_m2 += areas[f];
  }
  return figures;
}

}  // namespace

MeshEvaluation evaluateMesh(const TriangleMesh& truth, const std::vector<bool>& truth_region,
                            const TriangleMesh& estimate, const MeshEvaluationOptions& options) {
  MeshEvaluation evaluation;
  SurfaceSamples estimate_samples;
  if (estimate.faces.empty()) {
    estimate_samples.points = estimate.positions;
  } else {
    estimate_samples = sampleSurface(estimate, {}, options.samples, options.seed);
  }
  evaluation.estimate_samples = estimate_samples.points.size();
  {
    const SurfaceDistance to_truth(truth);
    const std::vector<float> distances = to_truth.distances(estimate_samples.points);
    evaluation.accuracy_mean_m = mean(distances);
    evaluation.accuracy_median_m = distances.empty() ? 0.0 : median(distances);
    for (size_t t = 0; t < kEvaluationThresholdsM.size(); ++t) {
      evaluation.precision[t] = shareWithin(distances, kEvaluationThresholdsM[t]);
    }
    if (!estimate.faces.empty()) {
      std::vector<double> sum(estimate.faces.size(), 0);
      std::vector<int> count(estimate.faces.size(), 0);
      for (size_t i = 0; i < distances.size(); ++i) {
        sum[estimate_samples.faces[i]] += distances[i];
        ++count[estimate_samples.faces[i]];
      }
      evaluation.face_error_m.resize(estimate.faces.size());
      for (size_t f = 0; f < estimate.faces.size(); ++f) {
        evaluation.face_error_m[f] = count[f] > 0 ? static_cast<float>(sum[f] / count[f]) : NAN;
      }
    }
  }
  const SurfaceDistance to_estimate(estimate);
  size_t samples = 0;
  evaluation.uncropped = recallOf(truth, {}, to_estimate, evaluation.precision, options, &samples);
  evaluation.truth_samples = samples;
  evaluation.cropped = truth_region.empty()
                           ? evaluation.uncropped
                           : recallOf(truth, truth_region, to_estimate, evaluation.precision, options, &samples);
  return evaluation;
}

}  // namespace hullmap
