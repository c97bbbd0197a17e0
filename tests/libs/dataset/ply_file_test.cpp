// SPDX-License-Identifier: GPL-3.0-or-later
// PLY files of clouds and meshes: what is written reads back the same, a
// file is whole or absent, and a broken one is named.
#include "dataset/ply_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "dataset/fused_cloud.h"
#include "dataset/triangle_mesh.h"
#include "support/temporary_folder.h"

namespace hullmap {
namespace {

namespace fs = std::filesystem;
using PlyFiles = testing_support::TemporaryFolderTest;

std::string messageOf(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

std::vector<FusedPoint> threePoints() {
  std::vector<FusedPoint> points(3);
  for (int i = 0; i < 3; ++i) {
    points[i].position = Eigen::Vector3f(10.0f + i, 6.0f, -2.0f + 0.001f * i);
    points[i].normal = Eigen::Vector3f(0, -1, 0);
    points[i].rgb = {static_cast<std::uint8_t>(10 * i), 200, 7};
    points[i].confidence = 0.25f * i;
    points[i].views = static_cast<std::uint16_t>(2 + i);
  }
  return points;
}

TEST_F(PlyFiles, AFusedCloudReadsBackAsWritten) {
  const std::string path = (root_ / "cloud.ply").string();
  FusedCloudWriter writer(path, {"a test"});
  const std::vector<FusedPoint> points = threePoints();
  writer.append({points[0]});
  writer.append({points[1], points[2]});
  EXPECT_FALSE(fs::exists(path));  // nothing appears before the end
  writer.finish();
  // Readable by others as any new file is (the umask's), not its owner's alone.
  const mode_t mask = umask(0);
  umask(mask);
  EXPECT_EQ(static_cast<unsigned>(fs::status(path).permissions()) & 0777u, 0666u & ~mask);
  const std::vector<FusedPoint> read = readFusedCloud(path);
  ASSERT_EQ(read.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read[i].position, points[i].position);
    EXPECT_EQ(read[i].normal, points[i].normal);
    EXPECT_EQ(read[i].rgb, points[i].rgb);
    EXPECT_EQ(read[i].confidence, points[i].confidence);
    EXPECT_EQ(read[i].views, points[i].views);
  }
}

TEST_F(PlyFiles, AnUnfinishedCloudLeavesNothingAndAnExistingFileIsKept) {
  const std::string path = (root_ / "cloud.ply").string();
  {
    FusedCloudWriter writer(path, {});
    writer.append(threePoints());
  }
  EXPECT_TRUE(fs::is_empty(root_));
  std::ofstream(path) << "mine";
  EXPECT_NE(messageOf([&] { FusedCloudWriter writer(path, {}); }).find(path), std::string::npos);
  EXPECT_EQ(fs::file_size(path), 4u);
}

TEST_F(PlyFiles, AMeshReadsBackWithItsNormalsColoursAndViews) {
  TriangleMesh mesh;
  mesh.positions = {{0, 0, 0}, {0.01f, 0, 0}, {0, 0.01f, 0}, {0.01f, 0.01f, 0}};
  mesh.normals.assign(4, Eigen::Vector3f(0, 0, 1));
  mesh.colours = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}};
  mesh.faces = {{0, 1, 2}, {1, 3, 2}};
  mesh.face_views = {3, 9};
  const std::string path = (root_ / "mesh.ply").string();
  writeTriangleMesh(path, mesh, {"a test"});
  const TriangleMesh read = readTriangleMesh(path);
  EXPECT_EQ(read.positions, mesh.positions);
  EXPECT_EQ(read.normals, mesh.normals);
  EXPECT_EQ(read.colours, mesh.colours);
  EXPECT_EQ(read.faces, mesh.faces);
  EXPECT_EQ(read.face_views, mesh.face_views);
  double area = 0;
  for (double a : read.faceAreas()) area += a;
  EXPECT_NEAR(area, 1e-4, 1e-10);
  EXPECT_NE(messageOf([&] { writeTriangleMesh(path, mesh, {}); }).find(path), std::string::npos);
}

TEST_F(PlyFiles, BrokenFilesAreNamedWithTheirProblem) {
  const auto write = [&](const std::string& name, const std::string& content) {
    const std::string path = (root_ / name).string();
    std::ofstream(path, std::ios::binary) << content;
    return path;
  };
  const std::string header = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
                             "property float y\nproperty float z\nend_header\n";
  const float two[6] = {0, 0, 0, 1, 1, 1};
  const std::string whole = header + std::string(reinterpret_cast<const char*>(two), sizeof(two));
  EXPECT_EQ(readPly(write("good.ply", whole)).vertex_count, 2u);
  const std::string ascii = write("ascii.ply", "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n");
  EXPECT_NE(messageOf([&] { readPly(ascii); }).find("only binary_little_endian"), std::string::npos);
  const std::string cut = write("cut.ply", whole.substr(0, whole.size() - 5));
  EXPECT_NE(messageOf([&] { readPly(cut); }).find(cut + ": PLY file shorter than its header says"), std::string::npos);
  const float with_nan[6] = {0, 0, 0, 1, NAN, 1};
  const std::string nan = write("nan.ply", header + std::string(reinterpret_cast<const char*>(with_nan), sizeof(with_nan)));
  EXPECT_NE(messageOf([&] { readPly(nan); }).find("NaN or infinite"), std::string::npos);
  std::string faces = header;
  faces.replace(faces.find("end_header"), 10, "element face 1\nproperty list uchar int vertex_indices\nend_header");
  const std::int32_t indices[3] = {0, 1, 7};
  const std::string bad_face = write("face.ply", faces + std::string(reinterpret_cast<const char*>(two), sizeof(two)) +
                                                     std::string(1, '\3') +
                                                     std::string(reinterpret_cast<const char*>(indices), sizeof(indices)));
  EXPECT_NE(messageOf([&] { readPly(bad_face); }).find("face 0 names vertex 7 of 2"), std::string::npos);
  EXPECT_NE(messageOf([&] { readTriangleMesh(write("points.ply", whole)); }).find("without faces"), std::string::npos);
}

}  // namespace
}  // namespace hullmap
