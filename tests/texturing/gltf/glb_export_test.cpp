// SPDX-License-Identifier: GPL-3.0-or-later
#include "gltf/glb_export.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "support/temporary_folder.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;

// A wavy plate of n x n vertices far from the world's origin (as a hull
// is, in a dive's frame), coloured or not.
TriangleMesh wavyPlate(int n, bool coloured) {
  TriangleMesh mesh;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const float x = 0.002f * i, y = 0.002f * j;
      mesh.positions.emplace_back(10 + x, 6.6f + y, -2 + 0.01f * std::sin(30 * x) * std::cos(20 * y));
      if (coloured) {
        mesh.colours.push_back({static_cast<std::uint8_t>(i % 256), static_cast<std::uint8_t>(j % 256), 128});
      }
    }
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const auto at = [&](int a, int b) { return static_cast<std::uint32_t>(b * n + a); };
      mesh.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      mesh.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  }
  return mesh;
}

// The Khronos validator's report on a file, and whether it passed.
struct Report {
  bool passed = false;
  std::string text;
};
Report validate(const fs::path& glb) {
  const std::string command = "node " HULLMAP_GLTF_VALIDATOR " '" + glb.string() + "' 2>&1";
  Report report;
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return report;
  char chunk[4096];
  while (const size_t read = std::fread(chunk, 1, sizeof chunk, pipe)) report.text.append(chunk, read);
  report.passed = pclose(pipe) == 0;
  return report;
}

using GlbExport = testing_support::TemporaryFolderTest;

TEST_F(GlbExport, PassesTheKhronosValidatorWithNothingToReport) {
  // 90,000 vertices need 32-bit indices; 400 fit 16-bit ones.
  for (const auto& [n, coloured] : {std::pair{300, true}, std::pair{20, false}}) {
    const fs::path glb = root_ / ("plate" + std::to_string(n) + ".glb");
    writeGlb(glb.string(), wavyPlate(n, coloured), {{"software", "hullmap"}, {"dive", {{"frames", 3}}}});
    const Report report = validate(glb);
    EXPECT_TRUE(report.passed) << report.text;
    EXPECT_NE(report.text.find("\"numErrors\": 0"), std::string::npos) << report.text;
    EXPECT_NE(report.text.find("\"numWarnings\": 0"), std::string::npos) << report.text;
  }
}

TEST_F(GlbExport, KeepsThePositionsInALocalFrameWhoseOffsetIsTheNodes) {
  const TriangleMesh mesh = wavyPlate(50, true);
  const fs::path glb = root_ / "plate.glb";
  writeGlb(glb.string(), mesh, {{"software", "hullmap"}});
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &error, &warning, glb.string())) << error;
  ASSERT_EQ(model.nodes.size(), 1u);
  const std::vector<double>& offset = model.nodes[0].translation;
  ASSERT_EQ(offset.size(), 3u);
  EXPECT_NEAR(offset[0], 10.049, 1e-9);  // the box's centre, to the millimetre
  const tinygltf::Primitive& primitive = model.meshes.at(0).primitives.at(0);
  const tinygltf::Accessor& positions = model.accessors.at(primitive.attributes.at("POSITION"));
  ASSERT_EQ(positions.count, mesh.positions.size());
  const tinygltf::BufferView& view = model.bufferViews.at(positions.bufferView);
  EXPECT_EQ(view.byteOffset % 4, 0u);
  const auto* local = reinterpret_cast<const float*>(model.buffers[0].data.data() + view.byteOffset);
  double largest_local = 0, largest_error = 0;
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis) {
      largest_local = std::max(largest_local, std::abs(static_cast<double>(local[3 * i + axis])));
      largest_error = std::max(largest_error, std::abs(local[3 * i + axis] + offset[axis] - mesh.positions[i][axis]));
    }
  }
  EXPECT_LT(largest_local, 0.06);  // small floats, about the node's origin
  EXPECT_LT(largest_error, 2e-6);  // what the world positions' own floats hold
  EXPECT_EQ(model.accessors.at(primitive.indices).componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
  EXPECT_TRUE(primitive.attributes.count("COLOR_0"));
  EXPECT_TRUE(model.materials.at(0).extensions.count("KHR_materials_unlit"));
  EXPECT_EQ(model.asset.extras.Get("software").Get<std::string>(), "hullmap");
}

TEST_F(GlbExport, RefusesAMeshWithoutFacesAndAnExistingFile) {
  TriangleMesh points = wavyPlate(5, false);
  points.faces.clear();
  EXPECT_THROW(writeGlb((root_ / "points.glb").string(), points, {}), InputError);
  EXPECT_FALSE(fs::exists(root_ / "points.glb"));
  const fs::path glb = root_ / "plate.glb";
  writeGlb(glb.string(), wavyPlate(5, false), {});
  const auto size = fs::file_size(glb);
  EXPECT_THROW(writeGlb(glb.string(), wavyPlate(8, false), {}), InputError);
  EXPECT_EQ(fs::file_size(glb), size);
}

}  // namespace
}  // namespace hullmap
