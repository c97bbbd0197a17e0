// SPDX-License-Identifier: GPL-3.0-or-later
// A textured model written by writeTexturedGlb and read back: every
// figure the file keeps comes back as it went in.
#include "gltf/glb_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/error.h"
#include "gltf/glb_export.h"
#include "support/temporary_folder.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

// A page of n x n squares (two faces each) far from the world's origin, as
// a hull is in a dive's frame, its image a smooth colour gradient (which
// JPEG keeps within a grey level or so) and its uvs spread over the page.
TexturePage gradientPage(int n, int size, float x0, int seed) {
  TexturePage page;
  page.image = cv::Mat3b(size, size);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      page.image(y, x) = cv::Vec3b(static_cast<uchar>(40 + (150 * x) / size), static_cast<uchar>(60 + (120 * y) / size),
                                   static_cast<uchar>(30 + seed * 50 + (50 * (x + y)) / size));
    }
  }
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      page.positions.emplace_back(x0 + 0.013f * i, -250.5f + 0.017f * j, 12.25f + 0.001f * static_cast<float>(i * j));
      page.uvs.emplace_back((0.5f + i * (size - 1.0f) / n) / size, (0.5f + j * (size - 1.0f) / n) / size);
    }
  }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      page.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      page.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return page;
}

TexturedMesh twoPagesAndUnseenFaces() {
  TexturedMesh model;
  model.pages.push_back(gradientPage(6, 64, 1000.0f, 0));
  model.pages.push_back(gradientPage(3, 32, 1000.5f, 1));
  // Two faces no view saw, with their vertex colours.
  TriangleMesh& unseen = model.untextured;
  unseen.positions = {{999.0f, -250.0f, 12.0f}, {999.1f, -250.0f, 12.0f}, {999.1f, -249.9f, 12.0f}, {999.0f, -249.9f, 12.1f}};
  unseen.colours = {{10, 20, 30}, {40, 50, 60}, {70, 80, 90}, {100, 110, 120}};
  unseen.faces = {{0, 1, 2}, {0, 2, 3}};
  return model;
}

using GlbImport = testing_support::TemporaryFolderTest;

TEST_F(GlbImport, ReadsBackThePagesPositionsUvsFacesAndExtrasThatWereWritten) {
  const TexturedMesh written = twoPagesAndUnseenFaces();
  const nlohmann::json extras = {{"software", "hullmap"}, {"dive", {{"frames", 3}, {"folder", "dives/one"}}}};
  const fs::path glb = root_ / "model.glb";
  writeTexturedGlb(glb.string(), written, extras);
  const TexturedModel read = readTexturedGlb(glb.string());

  EXPECT_EQ(read.extras, extras);
  ASSERT_EQ(read.textured.pages.size(), written.pages.size());
  EXPECT_EQ(read.textured.charts, 0u);  // not kept in the file
  EXPECT_EQ(read.textured.texels, 0);
  for (size_t p = 0; p < written.pages.size(); ++p) {
    SCOPED_TRACE("page " + std::to_string(p));
    const TexturePage &in = written.pages[p], &out = read.textured.pages[p];
    ASSERT_EQ(out.positions.size(), in.positions.size());
    ASSERT_EQ(out.uvs.size(), in.uvs.size());
    double worst_position = 0, worst_uv = 0;
    for (size_t v = 0; v < in.positions.size(); ++v) {
      worst_position = std::max(worst_position, static_cast<double>((out.positions[v] - in.positions[v]).cwiseAbs().maxCoeff()));
      worst_uv = std::max(worst_uv, static_cast<double>((out.uvs[v] - in.uvs[v]).cwiseAbs().maxCoeff()));
    }
    EXPECT_LT(worst_position, 1e-4) << "metres, 1000 m from the origin";
    EXPECT_EQ(worst_uv, 0.0) << "uvs are floats in the file as in memory";
    EXPECT_EQ(out.faces, in.faces);
    ASSERT_EQ(out.image.size(), in.image.size());
    cv::Mat difference;
    cv::absdiff(out.image, in.image, difference);
    const cv::Scalar mean = cv::mean(difference);
    for (int c = 0; c < 3; ++c) EXPECT_LT(mean[c], 3.0) << "JPEG's error, channel " << c;
    // Not the other page's image, nor the channels swapped (BGR in, BGR out).
    EXPECT_NEAR(out.image(in.image.rows / 2, in.image.cols / 2)[2], in.image(in.image.rows / 2, in.image.cols / 2)[2], 4);
  }

  const TriangleMesh& unseen = read.textured.untextured;
  ASSERT_EQ(unseen.positions.size(), written.untextured.positions.size());
  for (size_t v = 0; v < unseen.positions.size(); ++v) {
    EXPECT_LT((unseen.positions[v] - written.untextured.positions[v]).cwiseAbs().maxCoeff(), 1e-4) << "vertex " << v;
  }
  EXPECT_EQ(unseen.faces, written.untextured.faces);
}

TEST_F(GlbImport, ReadsAModelWithoutTextureAsFacesNoViewSaw) {
  TriangleMesh mesh;
  mesh.positions = {{1000.0f, 5.0f, -2.0f}, {1000.2f, 5.0f, -2.0f}, {1000.2f, 5.3f, -2.1f}, {1000.0f, 5.3f, -2.0f}};
  mesh.colours = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}};
  mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  const fs::path glb = root_ / "plain.glb";
  writeGlb(glb.string(), mesh, {{"software", "hullmap"}});
  const TexturedModel read = readTexturedGlb(glb.string());
  EXPECT_TRUE(read.textured.pages.empty());
  ASSERT_EQ(read.textured.untextured.positions.size(), mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    EXPECT_LT((read.textured.untextured.positions[v] - mesh.positions[v]).cwiseAbs().maxCoeff(), 1e-4) << "vertex " << v;
  }
  EXPECT_EQ(read.textured.untextured.faces, mesh.faces);
  EXPECT_EQ(read.extras, (nlohmann::json{{"software", "hullmap"}}));
}

TEST_F(GlbImport, RefusesAFileThatIsNotAGlbNamingIt) {
  const fs::path path = root_ / "not-a-model.glb";
  std::ofstream(path) << "this is text, not a glTF binary\n";
  try {
    readTexturedGlb(path.string());
    FAIL() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
}

TEST_F(GlbImport, RefusesAFileThatDoesNotExistNamingIt) {
  const fs::path path = root_ / "missing.glb";
  try {
    readTexturedGlb(path.string());
    FAIL() << "no InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace hullmap
