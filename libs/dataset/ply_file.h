// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace hullmap {

// The parts of a binary little-endian PLY file (Turk 1994; the format of
// every cloud and mesh hullmap reads and writes, and of MeshLab,
// CloudCompare and Open3D) that the stages use: every scalar property of
// the vertices, as float, and the faces as triangles.
struct PlyContent {
  size_t vertex_count = 0;
  std::map<std::string, std::vector<float>> vertex_properties;  // "x", "nx", "red", ...
  std::vector<std::array<std::uint32_t, 3>> triangles;          // polygons split into fans
  // The scalar face properties asked for, one value per triangle (a
  // polygon's for each of its triangles).
  std::map<std::string, std::vector<float>> face_properties;

  bool hasVertexProperty(const std::string& name) const { return vertex_properties.count(name) > 0; }
  // InputError naming `source` when the property is missing.
  const std::vector<float>& vertexProperty(const std::string& name, const std::string& source) const;
};

struct PlyReadOptions {
  bool faces = true;  // read the faces (else skipped, for a reader of points)
  // The faces' scalar properties to keep, where the file has them (the
  // simulator's hull mesh carries three the measures need not hold for its
  // 12 million faces).
  std::vector<std::string> face_properties;
};

// Reads a binary little-endian PLY. InputError naming the file and the
// problem: missing, not PLY, ASCII or big-endian, a property type that is
// not one of PLY's, no x y z, a face index out of range, a file shorter
// than its header promises, NaN or infinite coordinates.
PlyContent readPly(const std::string& path, const PlyReadOptions& options = {});

// Appends `size` bytes of a binary PLY's row as they lie in memory
// (little-endian on every CPU hullmap builds for, as the header says).
inline void appendPlyBytes(std::string& out, const void* bytes, size_t size) {
  out.append(static_cast<const char*>(bytes), size);
}

// The start of a binary little-endian PLY header up to the vertex element's
// count: "ply", the format line and `comments` one per line.
std::string plyHeaderStart(const std::vector<std::string>& comments);

}  // namespace hullmap
