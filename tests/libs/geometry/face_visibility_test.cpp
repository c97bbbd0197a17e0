// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/face_visibility.h"

#include <gtest/gtest.h>

#include "rig/default_rig.h"
#include "support/painted_plate.h"

namespace hullmap {
namespace {

using testing_support::appendPlate;

TEST(FaceVisibility, HidesWhatLiesBehindAnotherSurfaceAndMeasuresTheNearerViewLarger) {
  const StereoRig rig = defaultRig();
  auto camera = std::make_shared<const RefractiveCamera>(rig.left);
  // Two views along the axis: at the origin, and 0.2 m nearer the plate.
  RigidTransform nearer;
  nearer.translation = Eigen::Vector3d(0, 0, 0.2);
  const std::vector<FrameView> views = {{0, true, camera, RigidTransform{}, RigidTransform{}},
                                        {1, true, camera, nearer, nearer.inverse()}};
  TriangleMesh mesh;
  appendPlate(mesh, 20, 0.2, 0.6);                                  // 20 mm squares, 0.6 m away
  const std::uint32_t occluder = appendPlate(mesh, 1, 0.03, 0.45);  // a 6 cm square in front of its middle
  const MeshRayCaster caster(mesh);
  const std::vector<std::vector<FaceView>> visible = visibleViews(mesh, caster, views);

  // The plate's middle face pair lies behind the occluder from both views;
  // a face at the plate's edge beside it is seen by the far view; the
  // occluder by both.
  const auto face_at = [](int i, int j) { return static_cast<std::uint32_t>(2 * (j * 20 + i)); };
  EXPECT_TRUE(visible[face_at(10, 10)].empty());
  EXPECT_TRUE(visible[face_at(9, 9) + 1].empty());
  ASSERT_FALSE(visible[face_at(0, 10)].empty());
  EXPECT_EQ(visible[face_at(0, 10)][0].view, 0u);
  ASSERT_EQ(visible[occluder].size(), 2u);
  // Nearer, the occluder's face is larger in the image.
  EXPECT_GT(visible[occluder][1].projected_area_px2, visible[occluder][0].projected_area_px2);
  // Faces half behind the occluder are not called seen.
  size_t seen_by_far = 0;
  for (std::uint32_t f = 0; f < occluder; ++f) seen_by_far += !visible[f].empty() && visible[f][0].view == 0;
  EXPECT_GT(seen_by_far, 600u);
  EXPECT_LT(seen_by_far, 800u - 8u);
}

}  // namespace
}  // namespace hullmap
