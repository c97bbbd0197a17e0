// SPDX-License-Identifier: GPL-3.0-or-later
// Tanks and Temples' measures on surfaces whose distances are known.
#include "evaluation/mesh_evaluation.h"

#include <gtest/gtest.h>

namespace hullmap {
namespace {

// A square of side `side_m` in the plane z = `z`, two triangles.
TriangleMesh square(double side_m, float z) {
  TriangleMesh mesh;
  const float s = static_cast<float>(side_m);
  mesh.positions = {{0, 0, z}, {s, 0, z}, {0, s, z}, {s, s, z}};
  mesh.faces = {{0, 1, 2}, {1, 3, 2}};
  return mesh;
}

TEST(MeshEvaluation, ASurfaceAgainstItselfAndAgainstItsOffsetCopy) {
  MeshEvaluationOptions options;
  options.samples = 20000;
  const MeshEvaluation same = evaluateMesh(square(0.1, 0), {}, square(0.1, 0), options);
  EXPECT_LT(same.accuracy_mean_m, 1e-7);
  for (size_t t = 0; t < 3; ++t) {
    EXPECT_DOUBLE_EQ(same.precision[t], 1);
    EXPECT_DOUBLE_EQ(same.cropped.recall[t], 1);
    EXPECT_DOUBLE_EQ(same.cropped.f_score[t], 1);
  }
  // 1.5 mm off: beyond the 1 mm threshold, within 2 and 5.
  const MeshEvaluation off = evaluateMesh(square(0.1, 0), {}, square(0.1, 0.0015f), options);
  EXPECT_NEAR(off.accuracy_median_m, 0.0015, 1e-6);
  EXPECT_DOUBLE_EQ(off.precision[0], 0);
  EXPECT_DOUBLE_EQ(off.precision[1], 1);
  EXPECT_DOUBLE_EQ(off.cropped.recall[2], 1);
  EXPECT_EQ(off.face_error_m.size(), 2u);
}

TEST(MeshEvaluation, RecallCountsOnlyTheRegionWhereItIsCropped) {
  // The truth is twice as wide as the estimate: half of it is recalled,
  // all of it where the region is the estimate's half.
  TriangleMesh truth;
  truth.positions = {{0, 0, 0}, {0.1f, 0, 0}, {0, 0.1f, 0}, {0.1f, 0.1f, 0}, {0.2f, 0, 0}, {0.2f, 0.1f, 0}};
  truth.faces = {{0, 1, 2}, {1, 3, 2}, {1, 4, 3}, {4, 5, 3}};
  MeshEvaluationOptions options;
  options.samples = 20000;
  const MeshEvaluation evaluation = evaluateMesh(truth, {true, true, false, false}, square(0.1, 0), options);
  EXPECT_NEAR(evaluation.uncropped.recall[1], 0.5, 0.02);
  EXPECT_NEAR(evaluation.cropped.recall[1], 1, 1e-9);
  EXPECT_NEAR(evaluation.cropped.area_m2, 0.01, 1e-9);
  EXPECT_NEAR(evaluation.uncropped.area_m2, 0.02, 1e-9);
  // A cloud (no faces) is measured by its points.
  TriangleMesh cloud;
  cloud.positions = {{0.05f, 0.05f, 0.0005f}, {0.15f, 0.05f, 0.003f}};
  const MeshEvaluation of_cloud = evaluateMesh(truth, {}, cloud, options);
  EXPECT_EQ(of_cloud.estimate_samples, 2u);
  EXPECT_DOUBLE_EQ(of_cloud.precision[0], 0.5);
  EXPECT_DOUBLE_EQ(of_cloud.precision[2], 1);
}

}  // namespace
}  // namespace hullmap
