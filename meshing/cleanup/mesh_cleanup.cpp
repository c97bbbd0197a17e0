// SPDX-License-Identifier: GPL-3.0-or-later
#include "cleanup/mesh_cleanup.h"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <algorithm>
#include <cmath>

namespace hullmap {
namespace {

struct Traits : OpenMesh::DefaultTraits {
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status);
};
using Mesh = OpenMesh::TriMesh_ArrayKernelT<Traits>;

double faceArea(const Mesh& mesh, Mesh::FaceHandle face) {
  auto vertex = mesh.cfv_iter(face);
  const Mesh::Point a = mesh.point(*vertex), b = mesh.point(*++vertex), c = mesh.point(*++vertex);
  return 0.5 * OpenMesh::cross(b - a, c - a).norm();
}

void removeDegenerateFaces(Mesh& mesh, MeshCleanupCounts& counts) {
  for (Mesh::FaceHandle face : mesh.faces()) {
    if (faceArea(mesh, face) <= 1e-14) {
      mesh.delete_face(face, true);
      ++counts.faces_degenerate;
    }
  }
  mesh.garbage_collection();
}

void removeSmallComponents(Mesh& mesh, double min_area_m2, MeshCleanupCounts& counts) {
  OpenMesh::FPropHandleT<int> component;
  mesh.add_property(component);
  for (Mesh::FaceHandle face : mesh.faces()) mesh.property(component, face) = -1;
  std::vector<double> areas;
  std::vector<Mesh::FaceHandle> stack;
  for (Mesh::FaceHandle start : mesh.faces()) {
    if (mesh.property(component, start) >= 0) continue;
    const int id = static_cast<int>(areas.size());
    areas.push_back(0);
    stack.assign(1, start);
    mesh.property(component, start) = id;
    while (!stack.empty()) {
      const Mesh::FaceHandle face = stack.back();
      stack.pop_back();
      areas[id] += faceArea(mesh, face);
      for (Mesh::FaceHandle next : mesh.ff_range(face)) {
        if (mesh.property(component, next) < 0) {
          mesh.property(component, next) = id;
          stack.push_back(next);
        }
      }
    }
  }
  for (double area : areas) counts.components_removed += area < min_area_m2 ? 1 : 0;
  for (Mesh::FaceHandle face : mesh.faces()) {
    if (areas[mesh.property(component, face)] < min_area_m2) mesh.delete_face(face, true);
  }
  mesh.remove_property(component);
  mesh.garbage_collection();
}

// Fills each boundary loop whose largest extent is at most `largest_m`
// with a fan round a new vertex at its centroid: the holes meant here
// (a missed patch of a few centimetres on a plate) are nearly flat, and a
// fan keeps every new triangle attached to the boundary it closes.
void fillSmallHoles(Mesh& mesh, double largest_m, OpenMesh::VPropHandleT<std::int64_t> source,
                    MeshCleanupCounts& counts) {
  OpenMesh::HPropHandleT<bool> visited;
  mesh.add_property(visited);
  for (Mesh::HalfedgeHandle h : mesh.halfedges()) mesh.property(visited, h) = false;
  std::vector<std::vector<Mesh::VertexHandle>> holes;
  for (Mesh::HalfedgeHandle start : mesh.halfedges()) {
    if (!mesh.is_boundary(start) || mesh.property(visited, start)) continue;
    std::vector<Mesh::VertexHandle> loop;
    Mesh::HalfedgeHandle h = start;
    Mesh::Point low = mesh.point(mesh.from_vertex_handle(h)), high = low;
    do {
      mesh.property(visited, h) = true;
      const Mesh::VertexHandle vertex = mesh.from_vertex_handle(h);
      loop.push_back(vertex);
      low.minimize(mesh.point(vertex));
      high.maximize(mesh.point(vertex));
      h = mesh.next_halfedge_handle(h);
    } while (h != start && loop.size() <= mesh.n_vertices());
    if (h == start && loop.size() >= 3 && (high - low).norm() <= largest_m) holes.push_back(loop);
  }
  mesh.remove_property(visited);
  for (const std::vector<Mesh::VertexHandle>& loop : holes) {
    Mesh::Point centre(0, 0, 0);
    for (Mesh::VertexHandle vertex : loop) centre += mesh.point(vertex);
    centre /= static_cast<float>(loop.size());
    const Mesh::VertexHandle middle = mesh.add_vertex(centre);
    mesh.property(source, middle) = -1;
    // A boundary halfedge runs along the hole with the hole on its face
    // side: the new face takes the loop's vertices in the loop's order.
    bool whole = true;
    for (size_t i = 0; i < loop.size(); ++i) {
      if (!mesh.add_face(loop[i], loop[(i + 1) % loop.size()], middle).is_valid()) whole = false;
    }
    counts.holes_filled += whole ? 1 : 0;
  }
}

void decimate(Mesh& mesh, double max_error_m) {
  // The quadrics hold only the faces' planes, so nothing would keep a
  // boundary from sliding inwards along them (a plate shrinks to a sliver):
  // boundary vertices stay where they are.
  for (Mesh::VertexHandle vertex : mesh.vertices()) {
    if (mesh.is_boundary(vertex)) mesh.status(vertex).set_locked(true);
  }
  OpenMesh::Decimater::DecimaterT<Mesh> decimater(mesh);
  OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<Mesh>::Handle no_flips;
  decimater.add(quadric);
  decimater.add(no_flips);
  // The quadric error is a sum of squared distances to the planes of the
  // faces a vertex stands for: its bound is the square of a distance.
  decimater.module(quadric).set_max_err(max_error_m * max_error_m);
  decimater.initialize();
  mesh.request_face_normals();
  mesh.update_face_normals();
  decimater.decimate();
  mesh.garbage_collection();
}

}  // namespace

CleanMesh cleanMesh(const std::vector<Eigen::Vector3f>& points, const std::vector<std::array<std::uint32_t, 3>>& faces,
                    const MeshCleanupOptions& options, MeshCleanupCounts& counts) {
  Mesh mesh;
  OpenMesh::VPropHandleT<std::int64_t> source;
  mesh.add_property(source);
  std::vector<Mesh::VertexHandle> vertex_of(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    vertex_of[i] = mesh.add_vertex(Mesh::Point(points[i].x(), points[i].y(), points[i].z()));
    mesh.property(source, vertex_of[i]) = static_cast<std::int64_t>(i);
  }
  counts.faces_in = static_cast<long>(faces.size());
  // Faces refused below (and fans of a hole fill that would break the
  // manifold) are counted, not each reported on standard error.
  ::omerr().disable();
  for (const auto& face : faces) {
    // OpenMesh refuses (and reports on standard error) a face that would
    // make the mesh non-manifold; checked here first to count them quietly.
    const Mesh::VertexHandle a = vertex_of[face[0]], b = vertex_of[face[1]], c = vertex_of[face[2]];
    bool manifold = a != b && b != c && c != a;
    for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      const Mesh::HalfedgeHandle existing = mesh.find_halfedge(from, to);
      if (existing.is_valid() && !mesh.is_boundary(existing)) manifold = false;
    }
    for (Mesh::VertexHandle vertex : {a, b, c}) {
      if (!mesh.is_boundary(vertex)) manifold = false;
    }
    if (!manifold || !mesh.add_face(a, b, c).is_valid()) ++counts.faces_not_manifold;
  }
  // Points no face uses go; the rest keep their source numbers.
  for (Mesh::VertexHandle vertex : mesh.vertices()) {
    if (mesh.is_isolated(vertex)) mesh.delete_vertex(vertex, false);
  }
  mesh.garbage_collection();
  removeDegenerateFaces(mesh, counts);
  removeSmallComponents(mesh, options.min_component_m2, counts);
  if (options.fill_holes_m > 0) fillSmallHoles(mesh, options.fill_holes_m, source, counts);
  ::omerr().enable();
  if (options.max_error_m > 0) decimate(mesh, options.max_error_m);

  CleanMesh clean;
  for (Mesh::VertexHandle vertex : mesh.vertices()) {
    const Mesh::Point& p = mesh.point(vertex);
    clean.positions.emplace_back(p[0], p[1], p[2]);
    clean.source.push_back(mesh.property(source, vertex));
  }
  for (Mesh::FaceHandle face : mesh.faces()) {
    std::array<std::uint32_t, 3> indices{};
    int k = 0;
    for (Mesh::VertexHandle vertex : mesh.fv_range(face)) indices[k++] = static_cast<std::uint32_t>(vertex.idx());
    clean.faces.push_back(indices);
  }
  counts.faces_out = static_cast<long>(clean.faces.size());
  return clean;
}

}  // namespace hullmap
