// SPDX-License-Identifier: GPL-3.0-or-later
// The atlas of a painted plate seen by the default rig's left camera, whose
// image is formed exactly: each channel of each pixel shows the paint where
// that channel's own water ray meets the plate.
#include "atlas/texture_atlas.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "rig/default_rig.h"
#include "selection/view_selection.h"
#include "support/lit_plate.h"
#include "support/painted_plate.h"

namespace hullmap {
namespace {

using testing_support::appendPlate;
using testing_support::litPlateAlbedo;
using testing_support::litPlateImage;
using testing_support::paintedPlateImage;
using testing_support::platePaint;

constexpr double kPlateZ = 0.6;

// A plate of n x n squares across the view, at kPlateZ.
TriangleMesh plate(int n, double half_width) {
  TriangleMesh mesh;
  appendPlate(mesh, n, half_width, kPlateZ);
  return mesh;
}

// The faces of `mesh` whose corners all project into the camera's image
// get view 0, the others none.
std::vector<int> labelsOfTheFacesSeenWhole(const TriangleMesh& mesh, const CameraModel& camera) {
  std::vector<int> label(mesh.faces.size(), 0);
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    for (const std::uint32_t vertex : mesh.faces[f]) {
      if (!camera.project(mesh.positions[vertex].cast<double>(), Channel::kGreen)) label[f] = kNoView;
    }
  }
  return label;
}

// Each third texel of every face of the page (in both directions), with
// its point of the face.
template <typename Visit>
void forEachThirdTexel(const TexturePage& page, const Visit& visit) {
  for (const auto& face : page.faces) {
    Eigen::Vector2d uv[3];
    for (int i = 0; i < 3; ++i) {
      uv[i] = Eigen::Vector2d(page.uvs[face[i]].x() * page.image.cols, page.uvs[face[i]].y() * page.image.rows);
    }
    const double twice_area = (uv[1] - uv[0]).x() * (uv[2] - uv[0]).y() - (uv[1] - uv[0]).y() * (uv[2] - uv[0]).x();
    for (int y = 0; y < page.image.rows; y += 3) {
      for (int x = 0; x < page.image.cols; x += 3) {
        const Eigen::Vector2d q(x + 0.5, y + 0.5);
        Eigen::Vector3d bary;
        for (int i = 0; i < 3; ++i) {
          const Eigen::Vector2d &b = uv[(i + 1) % 3], &c = uv[(i + 2) % 3];
          bary[i] = ((b - q).x() * (c - q).y() - (b - q).y() * (c - q).x()) / twice_area;
        }
        if (bary.minCoeff() < 0) continue;
        Eigen::Vector3d point = Eigen::Vector3d::Zero();
        for (int i = 0; i < 3; ++i) point += bary[i] * page.positions[face[i]].cast<double>();
        visit(page.image(y, x), point);
      }
    }
  }
}

TEST(TextureAtlas, EachTexelShowsThePaintOfItsPointOfTheFace) {
  const StereoRig rig = defaultRig();
  auto camera = std::make_shared<const RefractiveCamera>(rig.left);
  const std::vector<FrameView> views = {{0, true, camera, RigidTransform{}, RigidTransform{}}};
  // Wide enough that the outer faces reach the image's corners, where the
  // port's chromatic aberration is largest; the plate's edge faces leave
  // the image and are seen by no view.
  const TriangleMesh mesh = plate(8, 0.5);
  const std::vector<int> label = labelsOfTheFacesSeenWhole(mesh, *camera);
  const cv::Mat3b image = paintedPlateImage(*camera, kPlateZ);
  const TexturedMesh textured = buildTextureAtlas(mesh, views, label, [&](size_t) { return image; });
  ASSERT_EQ(textured.pages.size(), 1u);
  EXPECT_EQ(textured.charts, 1u);  // every face seen comes from the one view, and they share edges
  EXPECT_GT(textured.untextured.faces.size(), 0u);
  const TexturePage& page = textured.pages[0];
  EXPECT_EQ(page.image.cols & (page.image.cols - 1), 0) << "a power of two";
  EXPECT_EQ(page.faces.size() + textured.untextured.faces.size(), mesh.faces.size());

  // Every texel inside a face: the paint where its point of the face lies.
  std::array<double, 3> error{};
  long texels = 0;
  forEachThirdTexel(page, [&](const cv::Vec3b& texel, const Eigen::Vector3d& point) {
    for (int c = 0; c < 3; ++c) error[c] += std::abs(texel[c] - platePaint(point.x(), point.y(), c));
    ++texels;
  });
  ASSERT_GT(texels, 10000);
  for (double& e : error) e /= texels;
  std::printf("mean texel error, grey levels: blue %.2f, green %.2f, red %.2f over %ld texels\n", error[0], error[1],
              error[2], texels);
  for (int c = 0; c < 3; ++c) EXPECT_LT(error[c], 2.5) << "channel " << c;
}

TEST(TextureAtlas, CompensatedTexelsShowTheAlbedoWhateverTheLightingOfTheirPixel) {
  const StereoRig rig = defaultRig();
  auto camera = std::make_shared<const RefractiveCamera>(rig.left);
  const std::vector<FrameView> views = {{0, true, camera, RigidTransform{}, RigidTransform{}}};
  const TriangleMesh mesh = plate(8, 0.5);
  const std::vector<int> label = labelsOfTheFacesSeenWhole(mesh, *camera);
  // The plate lies beyond the reference distance: even its middle is
  // darker in the image than its albedo, and towards the image's corners,
  // farther, more obliquely and in less of the beam, darker still.
  LightingModel lighting;
  lighting.attenuation_per_m = {0.3, 0.2, 0.35};
  for (int c = 0; c < 3; ++c) lighting.flat_field[1][c] = {-1.2, 0.3, 0};
  lighting.reference_distance_m = 0.5;
  const cv::Mat3b image = litPlateImage(*camera, true, RigidTransform{}, kPlateZ, 0.5, lighting);
  TextureAtlasOptions compensated;
  compensated.compensate = lighting;
  const TexturedMesh textured = buildTextureAtlas(mesh, views, label, [&](size_t) { return image; }, compensated);
  const TexturedMesh lit = buildTextureAtlas(mesh, views, label, [&](size_t) { return image; });
  ASSERT_EQ(textured.pages.size(), 1u);
  ASSERT_EQ(lit.pages.size(), 1u);

  // Compensated, each texel is its point's albedo, as an 8-bit value;
  // without, the image's value there: the albedo times the point's gain in
  // the view (at that channel's own pixel).
  const auto lit_value = [&](const Eigen::Vector3d& point, int c) {
    const std::optional<Eigen::Vector2d> pixel = camera->project(point, channelOfBgr(c));
    const double distance = point.norm(), cos_incidence = point.z() / distance;
    return storedValue(litPlateAlbedo(point.x(), point.y(), c) *
                       lighting.gain(c, true, *pixel, camera->imageSize(), distance, cos_incidence));
  };
  std::array<double, 3> error{}, worst{}, lit_error{}, lit_from_albedo{};
  long texels = 0;
  forEachThirdTexel(textured.pages[0], [&](const cv::Vec3b& texel, const Eigen::Vector3d& point) {
    for (int c = 0; c < 3; ++c) {
      const double e = std::abs(texel[c] - storedValue(litPlateAlbedo(point.x(), point.y(), c)));
      error[c] += e;
      worst[c] = std::max(worst[c], e);
    }
    ++texels;
  });
  long lit_texels = 0;
  forEachThirdTexel(lit.pages[0], [&](const cv::Vec3b& texel, const Eigen::Vector3d& point) {
    for (int c = 0; c < 3; ++c) {
      lit_error[c] += std::abs(texel[c] - lit_value(point, c));
      lit_from_albedo[c] += std::abs(texel[c] - storedValue(litPlateAlbedo(point.x(), point.y(), c)));
    }
    ++lit_texels;
  });
  ASSERT_GT(texels, 10000);
  ASSERT_EQ(lit_texels, texels);
  for (int c = 0; c < 3; ++c) {
    error[c] /= texels;
    lit_error[c] /= texels;
    lit_from_albedo[c] /= texels;
    std::printf("channel %d: compensated %.2f (worst %.0f) grey levels from the albedo; uncompensated %.2f from the "
                "lit image, %.1f from the albedo; %ld texels\n",
                c, error[c], worst[c], lit_error[c], lit_from_albedo[c], texels);
  }
  for (int c = 0; c < 3; ++c) {
    // Measured: 0.27 to 0.28, worst 2; 0.08; 44.7 to 46.3.
    EXPECT_LT(error[c], 0.8) << "channel " << c;
    EXPECT_LE(worst[c], 4) << "channel " << c;
    EXPECT_LT(lit_error[c], 0.5) << "channel " << c;
    EXPECT_GT(lit_from_albedo[c], 20) << "channel " << c;
  }
}

TEST(TextureAtlas, RefusesAChartLargerThanAPage) {
  const StereoRig rig = defaultRig();
  auto camera = std::make_shared<const RefractiveCamera>(rig.left);
  const std::vector<FrameView> views = {{0, true, camera, RigidTransform{}, RigidTransform{}}};
  const TriangleMesh mesh = plate(2, 0.2);
  const cv::Mat3b image(768, 1024, cv::Vec3b(0, 0, 0));
  TextureAtlasOptions small;
  small.max_page_px = 256;
  EXPECT_THROW(buildTextureAtlas(mesh, views, std::vector<int>(mesh.faces.size(), 0), [&](size_t) { return image; }, small),
               InputError);
}

}  // namespace
}  // namespace hullmap
