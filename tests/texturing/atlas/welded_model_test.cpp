// SPDX-License-Identifier: GPL-3.0-or-later
// A square of two faces as the atlas lays it out: each chart repeats the
// vertices it shares with the other, with texture coordinates of its own.
#include "atlas/welded_model.h"

#include <gtest/gtest.h>

namespace hullmap {
namespace {

// The square's corners, far from the origin as a hull is.
const Eigen::Vector3f kCorner[4] = {{500.1f, 20.0f, -3.0f}, {500.2f, 20.0f, -3.0f}, {500.2f, 20.1f, -3.0f}, {500.1f, 20.1f, -3.0f}};

// Face 0 (corners 0, 1, 2) and face 1 (corners 0, 2, 3) share the edge
// from corner 0 to corner 2. In two charts of one page: each face its own
// three vertices and texture coordinates.
TexturedMesh twoCharts() {
  TexturedMesh model;
  TexturePage& page = model.pages.emplace_back();
  page.image = cv::Mat3b(64, 64, cv::Vec3b(0, 0, 0));
  page.positions = {kCorner[0], kCorner[1], kCorner[2], kCorner[0], kCorner[2], kCorner[3]};
  page.uvs = {{0.1f, 0.1f}, {0.4f, 0.1f}, {0.4f, 0.4f}, {0.6f, 0.6f}, {0.9f, 0.9f}, {0.6f, 0.9f}};
  page.faces = {{0, 1, 2}, {3, 4, 5}};
  return model;
}

TEST(WeldedModel, WeldsTwoChartsSharingAnEdgeIntoOneMeshAndFindsTheirSeam) {
  const TexturedMesh model = twoCharts();
  const WeldedModel welded = weldModel(model);
  ASSERT_EQ(welded.mesh.positions.size(), 4u);
  ASSERT_EQ(welded.mesh.faces.size(), 2u);
  EXPECT_EQ(welded.page, (std::vector<int>{0, 0}));
  EXPECT_EQ(welded.face_in_page, (std::vector<std::uint32_t>{0, 1}));
  // The welded faces name the square's corners as the charts' faces do.
  for (std::uint32_t f = 0; f < 2; ++f) {
    const std::array<int, 3> corners = f == 0 ? std::array<int, 3>{0, 1, 2} : std::array<int, 3>{0, 2, 3};
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(welded.mesh.positions[welded.mesh.faces[f][i]], kCorner[corners[i]]) << "face " << f << " corner " << i;
    }
  }
  // The shared corners are one vertex each.
  EXPECT_EQ(welded.mesh.faces[0][0], welded.mesh.faces[1][0]);
  EXPECT_EQ(welded.mesh.faces[0][2], welded.mesh.faces[1][1]);

  const std::vector<SeamEdge> seams = seamEdges(model, welded);
  ASSERT_EQ(seams.size(), 1u);
  const SeamEdge& seam = seams[0];
  EXPECT_NE(seam.one.face, seam.other.face);
  const auto vertex = [&](const SeamEdge::Side& side, int corner) { return welded.mesh.faces[side.face][corner]; };
  // Both sides' corners are the same welded vertices, the lower first.
  EXPECT_EQ(vertex(seam.one, seam.one.start), vertex(seam.other, seam.other.start));
  EXPECT_EQ(vertex(seam.one, seam.one.end), vertex(seam.other, seam.other.end));
  EXPECT_LT(vertex(seam.one, seam.one.start), vertex(seam.one, seam.one.end));
  // And they are the shared edge's ends, corners 0 and 2 of the square.
  const Eigen::Vector3f& start = welded.mesh.positions[vertex(seam.one, seam.one.start)];
  const Eigen::Vector3f& end = welded.mesh.positions[vertex(seam.one, seam.one.end)];
  EXPECT_TRUE((start == kCorner[0] && end == kCorner[2]) || (start == kCorner[2] && end == kCorner[0]));

  // cornerUv gives each side its own chart's texture coordinates there.
  for (const SeamEdge::Side& side : {seam.one, seam.other}) {
    const TexturePage& page = model.pages[0];
    for (const int corner : {side.start, side.end}) {
      EXPECT_EQ(cornerUv(model, welded, side.face, corner), page.uvs[page.faces[side.face][corner]]);
    }
  }
  EXPECT_NE(cornerUv(model, welded, seam.one.face, seam.one.start),
            cornerUv(model, welded, seam.other.face, seam.other.start));
}

TEST(WeldedModel, FindsNoSeamInsideAChartWhoseFacesShareTheirVertices) {
  TexturedMesh model;
  TexturePage& page = model.pages.emplace_back();
  page.image = cv::Mat3b(64, 64, cv::Vec3b(0, 0, 0));
  page.positions = {kCorner[0], kCorner[1], kCorner[2], kCorner[3]};
  page.uvs = {{0.1f, 0.1f}, {0.4f, 0.1f}, {0.4f, 0.4f}, {0.1f, 0.4f}};
  page.faces = {{0, 1, 2}, {0, 2, 3}};
  const WeldedModel welded = weldModel(model);
  EXPECT_EQ(welded.mesh.positions.size(), 4u);
  EXPECT_EQ(welded.mesh.faces.size(), 2u);
  EXPECT_TRUE(seamEdges(model, welded).empty());
}

TEST(WeldedModel, FindsASeamBetweenPagesEvenWhereTheirUvsAreAlike) {
  // The same two faces on two pages, with the very same texture coordinates
  // at the shared corners: still two textures, so a seam.
  TexturedMesh model;
  for (int p = 0; p < 2; ++p) {
    TexturePage& page = model.pages.emplace_back();
    page.image = cv::Mat3b(64, 64, cv::Vec3b(0, 0, 0));
    page.positions = p == 0 ? std::vector<Eigen::Vector3f>{kCorner[0], kCorner[1], kCorner[2]}
                            : std::vector<Eigen::Vector3f>{kCorner[0], kCorner[2], kCorner[3]};
    page.uvs = p == 0 ? std::vector<Eigen::Vector2f>{{0.1f, 0.1f}, {0.4f, 0.1f}, {0.4f, 0.4f}}
                      : std::vector<Eigen::Vector2f>{{0.1f, 0.1f}, {0.4f, 0.4f}, {0.1f, 0.4f}};
    page.faces = {{0, 1, 2}};
  }
  const WeldedModel welded = weldModel(model);
  EXPECT_EQ(welded.mesh.positions.size(), 4u);
  EXPECT_EQ(welded.page, (std::vector<int>{0, 1}));
  EXPECT_EQ(welded.face_in_page, (std::vector<std::uint32_t>{0, 0}));
  const std::vector<SeamEdge> seams = seamEdges(model, welded);
  ASSERT_EQ(seams.size(), 1u);
  EXPECT_EQ(cornerUv(model, welded, seams[0].one.face, seams[0].one.start),
            cornerUv(model, welded, seams[0].other.face, seams[0].other.start));
}

TEST(WeldedModel, PutsTheUntexturedFacesLastAndFindsNoSeamWithThem) {
  // Face 0 textured, face 1 (sharing its edge) seen by no view.
  TexturedMesh model;
  TexturePage& page = model.pages.emplace_back();
  page.image = cv::Mat3b(64, 64, cv::Vec3b(0, 0, 0));
  page.positions = {kCorner[0], kCorner[1], kCorner[2]};
  page.uvs = {{0.1f, 0.1f}, {0.4f, 0.1f}, {0.4f, 0.4f}};
  page.faces = {{0, 1, 2}};
  model.untextured.positions = {kCorner[3], kCorner[2], kCorner[0]};
  model.untextured.faces = {{2, 1, 0}};
  const WeldedModel welded = weldModel(model);
  EXPECT_EQ(welded.mesh.positions.size(), 4u);
  EXPECT_EQ(welded.page, (std::vector<int>{0, WeldedModel::kUntextured}));
  EXPECT_EQ(welded.face_in_page, (std::vector<std::uint32_t>{0, 0}));
  EXPECT_EQ(welded.mesh.faces[1][0], welded.mesh.faces[0][0]);
  EXPECT_EQ(welded.mesh.faces[1][1], welded.mesh.faces[0][2]);
  EXPECT_TRUE(seamEdges(model, welded).empty());
}

}  // namespace
}  // namespace hullmap
