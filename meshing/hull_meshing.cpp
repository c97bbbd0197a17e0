// SPDX-License-Identifier: GPL-3.0-or-later
#include "hull_meshing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/elapsed.h"
#include "core/error.h"
#include "core/output_check.h"
#include "dataset/fused_cloud.h"
#include "dataset/triangle_mesh.h"
#include "reconstruction/point_thinning.h"

namespace hullmap {
namespace {

// Area-weighted mean of the normals of the faces round each vertex.
std::vector<Eigen::Vector3f> vertexNormals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3f> normals(mesh.positions.size(), Eigen::Vector3f::Zero());
  for (const auto& face : mesh.faces) {
    const Eigen::Vector3f weighted = (mesh.positions[face[1]] - mesh.positions[face[0]])
                                         .cross(mesh.positions[face[2]] - mesh.positions[face[0]]);
    for (std::uint32_t vertex : face) normals[vertex] += weighted;
  }
  for (Eigen::Vector3f& normal : normals) {
    if (normal.norm() > 0) normal.normalize();
  }
  return normals;
}

}  // namespace

HullMeshingSummary meshCloud(const HullMeshingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  checkNewFile(options.output);
  const std::vector<FusedPoint> read = readFusedCloud(options.cloud);
  if (read.size() < 3) {
    throw InputError(options.cloud + ": " + std::to_string(read.size()) + " points: too few to mesh");
  }
  HullMeshingSummary summary;
  summary.points = static_cast<long>(read.size());
  const std::vector<FusedPoint> cloud = thinToSpacing(read, options.spacing_m);
  summary.points_thinned = static_cast<long>(cloud.size());
  std::vector<Eigen::Vector3f> positions(cloud.size()), point_normals(cloud.size());
  for (size_t i = 0; i < cloud.size(); ++i) {
    positions[i] = cloud[i].position;
    point_normals[i] = cloud[i].normal;
  }

  // CGAL's algorithms report no progress of their own: a line per step, with its time.
  const auto step = [](const char* what, size_t count, std::chrono::steady_clock::time_point since) {
    std::fprintf(stderr, "mesh: %s (%zu) after %.1f s\n", what, count, secondsSince(since));
  };
  step(("reconstructing the surface by " + methodName(options.reconstruction.method)).c_str(), cloud.size(), start);
  const auto reconstruction_start = std::chrono::steady_clock::now();
  const TiledSurface surface = reconstructTiles(positions, point_normals, options.reconstruction, options.tiling);
  summary.tiles = static_cast<long>(surface.tile_seconds.size());
  summary.tiles_without_surface = surface.tiles_without_surface;
  for (double seconds : surface.tile_seconds) summary.seconds_slowest_tile = std::max(summary.seconds_slowest_tile, seconds);
  summary.faces_reconstructed = static_cast<long>(surface.triangles.size());
  summary.seconds_reconstruction = secondsSince(reconstruction_start);
  if (surface.triangles.empty()) throw InputError(options.cloud + ": the points make no surface");

  step("cleaning and decimating the triangles", surface.triangles.size(), start);
  const auto cleanup_start = std::chrono::steady_clock::now();
  const CleanMesh clean = cleanMesh(surface.positions, surface.triangles, options.cleanup, summary.cleanup);
  summary.seconds_cleanup = secondsSince(cleanup_start);

  TriangleMesh mesh;
  mesh.positions = clean.positions;
  mesh.faces = clean.faces;
  mesh.normals = vertexNormals(mesh);
  // Colours and views of the points; a vertex added to fill a hole takes
  // the mean of its neighbours' (every such vertex has only original
  // points round it).
  std::vector<Eigen::Vector3f> colour_sum(mesh.positions.size(), Eigen::Vector3f::Zero());
  std::vector<float> views(mesh.positions.size(), 0), neighbours(mesh.positions.size(), 0);
  std::vector<float> views_sum(mesh.positions.size(), 0);
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    if (clean.source[v] < 0) continue;
    const FusedPoint& point = cloud[clean.source[v]];
    colour_sum[v] = Eigen::Vector3f(point.rgb[0], point.rgb[1], point.rgb[2]);
    views[v] = point.views;
    neighbours[v] = 1;
  }
  for (const auto& face : mesh.faces) {
    for (std::uint32_t v : face) {
      if (clean.source[v] >= 0) continue;
      for (std::uint32_t w : face) {
        if (clean.source[w] < 0) continue;
        colour_sum[v] += colour_sum[w];
        views_sum[v] += views[w];
        neighbours[v] += 1;
      }
    }
  }
  mesh.colours.resize(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    if (clean.source[v] < 0 && neighbours[v] > 0) views[v] = views_sum[v] / neighbours[v];
    const Eigen::Vector3f colour = neighbours[v] > 0 ? Eigen::Vector3f(colour_sum[v] / neighbours[v]) : Eigen::Vector3f(128, 128, 128);
    for (int c = 0; c < 3; ++c) mesh.colours[v][c] = static_cast<std::uint8_t>(std::lround(std::clamp(colour[c], 0.0f, 255.0f)));
  }
  mesh.face_views.resize(mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    mesh.face_views[f] = static_cast<std::uint16_t>(std::lround((views[face[0]] + views[face[1]] + views[face[2]]) / 3));
  }
  for (double area : mesh.faceAreas()) summary.area_m2 += area;
  summary.vertices = static_cast<long>(mesh.positions.size());
  summary.faces = static_cast<long>(mesh.faces.size());
  writeTriangleMesh(options.output, mesh, {"hullmap hull mesh: world frame, metres", "from " + options.cloud});
  summary.seconds = secondsSince(start);
  return summary;
}

}  // namespace hullmap
