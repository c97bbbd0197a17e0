// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hullmap {

// A triangle mesh in the world frame, metres: the meshing stage's output,
// the texturing and coverage stages' input.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;              // per vertex, unit; may be empty
  std::vector<std::array<std::uint8_t, 3>> colours;  // per vertex, RGB; may be empty
  std::vector<std::array<std::uint32_t, 3>> faces;   // counter-clockwise seen from the cameras
  std::vector<std::uint16_t> face_views;             // per face; may be empty

  // The area of each face, m^2.
  std::vector<double> faceAreas() const;
};

// The pairs of faces that share an edge, among the faces `included` keeps:
// for each edge, its first face with each later one, in the order of the
// later faces (an edge of more than two faces pairs the first with each).
std::vector<std::pair<std::uint32_t, std::uint32_t>> facesSharingEdges(
    const TriangleMesh& mesh, const std::function<bool(std::uint32_t)>& included);

// Binary little-endian PLY: vertices x y z (float), with nx ny nz (float)
// and red green blue (uchar) where the mesh has them; faces
// vertex_indices (uchar count, int indices) and views (ushort) where it
// has them (README, "Fusion and meshing"). Atomic, and never over an existing file
// (InputError).
void writeTriangleMesh(const std::string& path, const TriangleMesh& mesh, const std::vector<std::string>& comments);

// Any binary little-endian PLY with faces (hullmap's, the simulator's
// hull_mesh.ply, MeshLab's, Open3D's); normals, colours and views where it
// has them. InputError naming the file otherwise, or, with `faces_required`,
// where it has no face (else a cloud: the mesh's points without faces).
TriangleMesh readTriangleMesh(const std::string& path, bool faces_required = true);

}  // namespace hullmap
