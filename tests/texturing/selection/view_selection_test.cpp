// SPDX-License-Identifier: GPL-3.0-or-later
#include "selection/view_selection.h"

#include <gtest/gtest.h>

#include "support/painted_plate.h"

namespace hullmap {
namespace {

TEST(PottsViewSelection, TakesEachFacesLargestViewWithoutSmoothnessAndNoViewWhereNoneSees) {
  TriangleMesh mesh;
  testing_support::appendPlate(mesh, 2, 0.02, 0.5);  // 8 faces
  std::vector<std::vector<FaceView>> visible(mesh.faces.size());
  for (std::uint32_t f = 0; f + 1 < mesh.faces.size(); ++f) {
    // View 1 sees the even faces larger, view 0 the odd ones.
    const float even = f % 2 == 0 ? 2.0f : 1.0f;
    visible[f] = {{0, 3.0f - even}, {1, even}};
  }
  const std::vector<int> label = pottsViewPerFace(mesh, visible, {/*smoothness=*/0.0}).label;
  for (std::uint32_t f = 0; f + 1 < mesh.faces.size(); ++f) EXPECT_EQ(label[f], f % 2 == 0 ? 1 : 0) << f;
  EXPECT_EQ(label.back(), kNoView);
}

}  // namespace
}  // namespace hullmap
