// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/triangle_mesh.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/ply_file.h"

namespace hullmap {

std::vector<double> TriangleMesh::faceAreas() const {
  std::vector<double> areas(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const Eigen::Vector3d a = positions[faces[f][0]].cast<double>();
    const Eigen::Vector3d b = positions[faces[f][1]].cast<double>();
    const Eigen::Vector3d c = positions[faces[f][2]].cast<double>();
    areas[f] = 0.5 * (b - a).cross(c - a).norm();
  }
  return areas;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> facesSharingEdges(
    const TriangleMesh& mesh, const std::function<bool(std::uint32_t)>& included) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::unordered_map<std::uint64_t, std::uint32_t> first_face_of_edge;
  for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
    if (!included(f)) continue;
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = mesh.faces[f][i], b = mesh.faces[f][(i + 1) % 3];
      const std::uint64_t edge = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      const auto [found, inserted] = first_face_of_edge.emplace(edge, f);
      if (!inserted) pairs.emplace_back(found->second, f);
    }
  }
  return pairs;
}

void writeTriangleMesh(const std::string& path, const TriangleMesh& mesh, const std::vector<std::string>& comments) {
  const bool normals = mesh.normals.size() == mesh.positions.size() && !mesh.positions.empty();
  const bool colours = mesh.colours.size() == mesh.positions.size() && !mesh.positions.empty();
  const bool views = mesh.face_views.size() == mesh.faces.size() && !mesh.faces.empty();
  std::string content = plyHeaderStart(comments);
  content += "element vertex " + std::to_string(mesh.positions.size()) +
             "\nproperty float x\nproperty float y\nproperty float z\n";
  if (normals) content += "property float nx\nproperty float ny\nproperty float nz\n";
  if (colours) content += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  content += "element face " + std::to_string(mesh.faces.size()) + "\nproperty list uchar int vertex_indices\n";
  if (views) content += "property ushort views\n";
  content += "end_header\n";
  content.reserve(content.size() + mesh.positions.size() * 27 + mesh.faces.size() * 15);
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    appendPlyBytes(content, mesh.positions[i].data(), 3 * sizeof(float));
    if (normals) appendPlyBytes(content, mesh.normals[i].data(), 3 * sizeof(float));
    if (colours) appendPlyBytes(content, mesh.colours[i].data(), 3);
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const std::uint8_t three = 3;
    appendPlyBytes(content, &three, 1);
    for (std::uint32_t index : mesh.faces[f]) {
      const std::int32_t value = static_cast<std::int32_t>(index);
      appendPlyBytes(content, &value, sizeof(value));
    }
    if (views) appendPlyBytes(content, &mesh.face_views[f], sizeof(std::uint16_t));
  }
  writeFileAtomically(path, content, ExistingFile::kKeep);
}

TriangleMesh readTriangleMesh(const std::string& path, bool faces_required) {
  PlyReadOptions options;
  options.face_properties = {"views"};
  const PlyContent ply = readPly(path, options);
  if (faces_required && ply.triangles.empty()) throw InputError(path + ": PLY without faces: not a mesh");
  TriangleMesh mesh;
  const std::vector<float>&x = ply.vertexProperty("x", path), &y = ply.vertexProperty("y", path),
                           &z = ply.vertexProperty("z", path);
  mesh.positions.resize(ply.vertex_count);
  for (size_t i = 0; i < ply.vertex_count; ++i) mesh.positions[i] = {x[i], y[i], z[i]};
  if (ply.hasVertexProperty("nx") && ply.hasVertexProperty("ny") && ply.hasVertexProperty("nz")) {
    const std::vector<float>&nx = ply.vertex_properties.at("nx"), &ny = ply.vertex_properties.at("ny"),
                             &nz = ply.vertex_properties.at("nz");
    mesh.normals.resize(ply.vertex_count);
    for (size_t i = 0; i < ply.vertex_count; ++i) mesh.normals[i] = {nx[i], ny[i], nz[i]};
  }
  if (ply.hasVertexProperty("red") && ply.hasVertexProperty("green") && ply.hasVertexProperty("blue")) {
    const std::vector<float>&r = ply.vertex_properties.at("red"), &g = ply.vertex_properties.at("green"),
                             &b = ply.vertex_properties.at("blue");
    mesh.colours.resize(ply.vertex_count);
    for (size_t i = 0; i < ply.vertex_count; ++i) {
      mesh.colours[i] = {static_cast<std::uint8_t>(r[i]), static_cast<std::uint8_t>(g[i]), static_cast<std::uint8_t>(b[i])};
    }
  }
  mesh.faces = ply.triangles;
  if (const auto views = ply.face_properties.find("views"); views != ply.face_properties.end()) {
    mesh.face_views.reserve(views->second.size());
    for (float value : views->second) mesh.face_views.push_back(static_cast<std::uint16_t>(value));
  }
  return mesh;
}

}  // namespace hullmap
