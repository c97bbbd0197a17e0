// SPDX-License-Identifier: GPL-3.0-or-later
// The painted plate (support/painted_plate.h) seen by the default rig's
// left camera, textured from that camera's exact image and rendered back
// into it.
#include "evaluation/model_rendering.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "rig/default_rig.h"
#include "selection/view_selection.h"
#include "support/painted_plate.h"

namespace hullmap {
namespace {

using testing_support::appendPlate;
using testing_support::paintedPlateImage;
using testing_support::platePaint;

constexpr double kPlateZ = 0.6, kHalfWidth = 0.5;
constexpr int kSquares = 32;  // a side; 3 cm squares

struct PlateScene {
  std::shared_ptr<const RefractiveCamera> camera;
  cv::Mat3b image;        // as the camera forms it, each channel where its own ray meets the plate
  std::vector<int> label;  // per face of the plate
  TexturedMesh textured;   // camera frame = world frame
};

// The plate across the whole view (its edge faces, leaving the image, seen
// by no view), textured from the one image.
PlateScene plateScene() {
  PlateScene scene;
  scene.camera = std::make_shared<const RefractiveCamera>(defaultRig().left);
  const std::vector<FrameView> views = {{0, true, scene.camera, RigidTransform{}, RigidTransform{}}};
  TriangleMesh mesh;
  appendPlate(mesh, kSquares, kHalfWidth, kPlateZ);
  std::vector<int>& label = scene.label;
  label.assign(mesh.faces.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (const std::uint32_t vertex : mesh.faces[f]) {
      if (!scene.camera->project(mesh.positions[vertex].cast<double>(), Channel::kGreen)) label[f] = kNoView;
    }
  }
  scene.image = paintedPlateImage(*scene.camera, kPlateZ);
  scene.textured = buildTextureAtlas(mesh, views, label, [&](size_t) { return scene.image; });
  return scene;
}

// Where pixel (u, v)'s green ray meets the plate.
std::optional<Eigen::Vector3d> greenPoint(const CameraModel& camera, int u, int v) {
  const std::optional<Ray> ray = camera.backproject(Eigen::Vector2d(u, v), Channel::kGreen);
  return ray ? ray->pointAtZ(kPlateZ) : std::nullopt;
}

// The face of the plate (appendPlate's numbering) at a point of it; -1 off it.
int plateFace(const Eigen::Vector3d& point) {
  const double side = 2 * kHalfWidth / kSquares;
  const double x = (point.x() + kHalfWidth) / side, y = (point.y() + kHalfWidth) / side;
  const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
  if (i < 0 || j < 0 || i >= kSquares || j >= kSquares) return -1;
  // Each square's first face lies below its diagonal from (i, j) to (i + 1, j + 1).
  return 2 * (j * kSquares + i) + (x - i >= y - j ? 0 : 1);
}

TEST(ModelRendering, ShowsThePaintWhereEachPixelsGreenRayMeetsTheModel) {
  const PlateScene scene = plateScene();
  const WeldedModel welded = weldModel(scene.textured);
  const MeshRayCaster caster(welded.mesh);
  const PixelRays rays(*scene.camera, Channel::kGreen);
  const RenderedModel rendered = renderModel(scene.textured, welded, caster, rays, RigidTransform{});
  ASSERT_EQ(rendered.colour.size(), scene.image.size());
  ASSERT_EQ(rendered.covered.size(), scene.image.size());

  // Truth: each channel of the paint at the green ray's point (the
  // texture holds each channel's colour of its point, so the rendering is
  // free of chromatic aberration); in green that is the image itself.
  double error[3] = {0, 0, 0}, green_against_image = 0, worst_surface = 0;
  long covered = 0, seen_untextured = 0, coverage_wrong = 0, textured_seen = 0;
  for (int v = 0; v < rendered.colour.rows; ++v) {
    for (int u = 0; u < rendered.colour.cols; ++u) {
      const cv::Vec3f& surface = rendered.surface(v, u);
      // Truth for coverage: the pixel sees a face of the plate that a view textured.
      const std::optional<Eigen::Vector3d> seen = greenPoint(*scene.camera, u, v);
      const int face = seen ? plateFace(*seen) : -1;
      const bool textured = face >= 0 && scene.label[face] != kNoView;
      textured_seen += textured;
      coverage_wrong += textured != (rendered.covered(v, u) != 0);
      if (!rendered.covered(v, u)) {
        EXPECT_EQ(rendered.colour(v, u), cv::Vec3b(0, 0, 0));
        seen_untextured += std::isfinite(surface[0]);
        continue;
      }
      ++covered;
      const std::optional<Eigen::Vector3d>& point = seen;
      ASSERT_TRUE(point) << u << ", " << v;
      worst_surface = std::max(worst_surface, (Eigen::Vector3d(surface[0], surface[1], surface[2]) - *point).cwiseAbs().maxCoeff());
      for (int c = 0; c < 3; ++c) {
        error[c] += std::abs(rendered.colour(v, u)[c] - platePaint(point->x(), point->y(), c));
      }
      green_against_image += std::abs(static_cast<double>(rendered.colour(v, u)[1]) - scene.image(v, u)[1]);
    }
  }
  const long pixels = static_cast<long>(rendered.colour.total());
  for (double& e : error) e /= covered;
  green_against_image /= covered;
  std::printf("covered %.1f %% of the image (untextured faces %ld pixels, coverage wrong at %ld); mean error, grey levels: blue %.2f, "
              "green %.2f, red %.2f; green against the image %.2f; surface within %.2g m\n",
              100.0 * covered / pixels, seen_untextured, coverage_wrong, error[0], error[1], error[2], green_against_image, worst_surface);
  EXPECT_GT(covered, 0.8 * pixels);
  EXPECT_LT(coverage_wrong, 1e-4 * pixels) << "pixels covered where no textured face is seen, or not where one is";
  EXPECT_GT(seen_untextured, 0) << "the plate's edge faces, seen by no view: a surface but no colour";
  // Two bilinear resamplings (image to texels, texels to pixels) of a
  // pattern a few pixels a period blur it by about 2 grey levels.
  for (int c = 0; c < 3; ++c) EXPECT_LT(error[c], 2.5) << "channel " << c;
  EXPECT_LT(green_against_image, 2.5);
  EXPECT_LT(worst_surface, 1e-4) << "metres";
}

TEST(ModelRendering, PlacesTheModelByTheCamerasPose) {
  // The same plate in a world where the camera stands turned and moved:
  // the same rendering, and the surface still in the camera's frame.
  const PlateScene scene = plateScene();
  const WeldedModel welded = weldModel(scene.textured);
  const RenderedModel at_origin =
      renderModel(scene.textured, welded, MeshRayCaster(welded.mesh), PixelRays(*scene.camera, Channel::kGreen), RigidTransform{});

  RigidTransform world_from_camera;
  world_from_camera.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.2, -1, 0.4).normalized()));
  world_from_camera.translation = Eigen::Vector3d(3.0, -1.5, 2.0);
  TexturedMesh moved = scene.textured;
  const auto place = [&](std::vector<Eigen::Vector3f>& positions) {
    for (Eigen::Vector3f& p : positions) p = (world_from_camera * p.cast<double>()).cast<float>();
  };
  for (TexturePage& page : moved.pages) place(page.positions);
  place(moved.untextured.positions);
  const WeldedModel moved_welded = weldModel(moved);
  ASSERT_EQ(moved_welded.mesh.positions.size(), welded.mesh.positions.size());
  const RenderedModel placed = renderModel(moved, moved_welded, MeshRayCaster(moved_welded.mesh),
                                           PixelRays(*scene.camera, Channel::kGreen), world_from_camera);

  long both = 0, either = 0;
  double colour_difference = 0, worst_surface = 0;
  for (int v = 0; v < placed.colour.rows; ++v) {
    for (int u = 0; u < placed.colour.cols; ++u) {
      const bool a = at_origin.covered(v, u), b = placed.covered(v, u);
      either += a || b;
      if (!(a && b)) continue;
      ++both;
      for (int c = 0; c < 3; ++c) colour_difference += std::abs(at_origin.colour(v, u)[c] - placed.colour(v, u)[c]) / 3.0;
      for (int c = 0; c < 3; ++c) worst_surface = std::max(worst_surface, static_cast<double>(std::abs(at_origin.surface(v, u)[c] - placed.surface(v, u)[c])));
    }
  }
  ASSERT_GT(both, 0);
  colour_difference /= both;
  std::printf("placed: %ld of %ld pixels covered by both, mean colour difference %.3f, surface within %.2g m\n", both,
              either, colour_difference, worst_surface);
  EXPECT_GT(both, 0.999 * either);
  EXPECT_LT(colour_difference, 0.2);
  EXPECT_LT(worst_surface, 1e-4);
}

}  // namespace
}  // namespace hullmap
