// SPDX-License-Identifier: GPL-3.0-or-later
#include "atlas/texture_atlas.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <unordered_map>

#include "atlas/chart_packing.h"
#include "atlas/chart_raster.h"
#include "core/disjoint_sets.h"
#include "core/error.h"
#include "restoration/channel_sampling.h"
#include "selection/view_selection.h"

namespace hullmap {
namespace {

// A chart: its faces, its view, its corners' green projections and where it lies on its page.
struct Chart {
  int view = kNoView;
  std::vector<std::uint32_t> faces;
  std::vector<std::uint32_t> vertices;     // the mesh's, each once
  std::vector<Eigen::Vector2d> projected;  // per vertex: pixel in the view's image, turned as the chart is laid out
  std::vector<std::array<std::uint32_t, 3>> corners;  // per face: its corners in `vertices`
  int x0 = 0, y0 = 0, width = 0, height = 0;  // its rectangle in those coordinates, padding included
  int page = 0, page_x = 0, page_y = 0;       // where that rectangle lies
};

// The faces of each view, grouped into charts through the edges they share.
std::vector<Chart> chartsOf(const TriangleMesh& mesh, const std::vector<int>& label) {
  DisjointSets<std::uint32_t> charts(mesh.faces.size());  // faces joined into charts
  for (const auto& [a, b] : facesSharingEdges(mesh, [&](std::uint32_t f) { return label[f] != kNoView; })) {
    if (label[a] == label[b]) charts.join(a, b);
  }
  std::map<std::uint32_t, size_t> chart_of_root;
  std::vector<Chart> result;
  for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
    if (label[f] == kNoView) continue;
    const auto [entry, inserted] = chart_of_root.emplace(charts.root(f), result.size());
    if (inserted) {
      result.emplace_back();
      result.back().view = label[f];
    }
    result[entry->second].faces.push_back(f);
  }
  return result;
}

// A chart's bounding rectangle's area, turned by `angle`.
double turnedArea(const std::vector<Eigen::Vector2d>& points, double angle) {
  const Eigen::Rotation2Dd turn(angle);
  Eigen::Vector2d low = turn * points.front(), high = low;
  for (const Eigen::Vector2d& p : points) {
    low = low.cwiseMin(turn * p);
    high = high.cwiseMax(turn * p);
  }
  return (high - low).prod();
}

// Turns the chart's layout (its projected corners) to the whole degree at
// which its bounding rectangle is smallest, where that saves at least a
// quarter of the rectangle: a long chart lying diagonally in the image
// would otherwise take a page's worth of empty texels. Each texel still
// shows its point of the face, sampled where each channel projects it
// (fillChart); only where the texels lie changes. Unturned, a chart's
// texels are its view's pixels, and its green channel is read without
// interpolation: the quarter keeps that sharpness for charts that would
// gain little.
void turnToSmallestRectangle(Chart& chart) {
  constexpr double kDegree = 3.14159265358979323846 / 180;
  const double unturned = turnedArea(chart.projected, 0);
  double best_angle = 0, best = unturned;
  for (int degrees = 1; degrees < 90; ++degrees) {
    const double area = turnedArea(chart.projected, degrees * kDegree);
    if (area < best) {
      best = area;
      best_angle = degrees * kDegree;
    }
  }
  if (!(best < 0.75 * unturned)) return;
  const Eigen::Rotation2Dd turn(best_angle);
  for (Eigen::Vector2d& p : chart.projected) p = turn * p;
}

// The chart's vertices (each face's corners numbered among them) projected
// into its view, its layout turned where that saves room, and its
// rectangle there.
void placeInView(Chart& chart, const TriangleMesh& mesh, const FrameView& view, int padding) {
  std::unordered_map<std::uint32_t, std::uint32_t> index;
  for (const std::uint32_t f : chart.faces) {
    std::array<std::uint32_t, 3>& corners = chart.corners.emplace_back();
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t vertex = mesh.faces[f][i];
      const auto [entry, inserted] = index.emplace(vertex, static_cast<std::uint32_t>(chart.vertices.size()));
      corners[i] = entry->second;
      if (!inserted) continue;
      chart.vertices.push_back(vertex);
      const Eigen::Vector3d in_camera = view.camera_from_world * mesh.positions[vertex].cast<double>();
      // The face was seen whole: its corners project (unbounded, for the
      // rounding of a corner on the image's very edge).
      const std::optional<ProjectionWithJacobian> pixel =
          view.camera->projectWithJacobian(in_camera, Channel::kGreen, ImageBounds::kUnbounded);
      chart.projected.push_back(pixel ? pixel->pixel : Eigen::Vector2d::Zero());
    }
  }
  turnToSmallestRectangle(chart);
  Eigen::Vector2d low = chart.projected.front(), high = low;
  for (const Eigen::Vector2d& p : chart.projected) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  chart.x0 = static_cast<int>(std::floor(low.x())) - padding;
  chart.y0 = static_cast<int>(std::floor(low.y())) - padding;
  chart.width = static_cast<int>(std::ceil(high.x())) + padding - chart.x0 + 1;
  chart.height = static_cast<int>(std::ceil(high.y())) + padding - chart.y0 + 1;
}

// A page's side for `used` texels: a power of two (WebGL 1 viewers
// mipmap no other size, and the validator notes any other), else, beyond
// `max_px`, a multiple of 4 (some viewers' uploads want whole words a row).
int pageSide(int used, int max_px) {
  int side = 1;
  while (side < used) side *= 2;
  return side <= max_px ? side : (used + 3) / 4 * 4;
}

// Each texel of the chart's rectangle on its page: the point of the face
// it lies in (or, in the padding, of the face it lies nearest), sampled per
// channel where that channel projects it. Returns the texels sampled.
long fillChart(const Chart& chart, const TriangleMesh& mesh, const FrameView& view, const cv::Mat3b& image,
               int padding, const std::optional<LightingModel>& compensate, cv::Mat3b& page) {
  std::vector<std::array<Eigen::Vector2d, 3>> triangles;
  for (const auto& [a, b, c] : chart.corners) triangles.push_back({chart.projected[a], chart.projected[b], chart.projected[c]});
  const std::vector<TexelFace> texels = texelFaces(triangles, chart.x0, chart.y0, chart.width, chart.height, padding);
  long sampled = 0;
  for (int y = 0; y < chart.height; ++y) {
    for (int x = 0; x < chart.width; ++x) {
      const TexelFace& texel_face = texels[static_cast<size_t>(y) * chart.width + x];
      if (!texel_face.found) continue;
      const auto& corners = mesh.faces[chart.faces[texel_face.triangle]];
      Eigen::Vector3d world = Eigen::Vector3d::Zero();
      for (int i = 0; i < 3; ++i) world += texel_face.bary[i] * mesh.positions[corners[i]].cast<double>();
      const Eigen::Vector3d in_camera = view.camera_from_world * world;
      cv::Vec3b& texel = page(chart.page_y + y, chart.page_x + x);
      if (compensate) {
        const Eigen::Vector3f edge1 = mesh.positions[corners[1]] - mesh.positions[corners[0]];
        const Eigen::Vector3f edge2 = mesh.positions[corners[2]] - mesh.positions[corners[0]];
        const Eigen::Vector3d normal = view.camera_from_world.rotation * edge1.cross(edge2).cast<double>();
        const double distance = in_camera.norm(), cos_incidence = cosOfIncidence(normal, in_camera);
        for (int c = 0; c < 3; ++c) {
          const std::optional<Eigen::Vector2d> pixel = view.camera->project(in_camera, channelOfBgr(c));
          const std::optional<float> value = pixel ? bilinearSample(image, pixel->x(), pixel->y(), c) : std::nullopt;
          if (!value) continue;
          const double gain = compensate->gain(c, view.left, *pixel, view.camera->imageSize(), distance, cos_incidence);
          texel[c] = static_cast<uchar>(storedValue(linearIntensity(*value) / gain));
        }
      } else {
        for (int c = 0; c < 3; ++c) {
          if (const std::optional<float> value = channelSeenAt(image, *view.camera, in_camera, c)) texel[c] = toByte(*value);
        }
      }
      ++sampled;
    }
  }
  return sampled;
}

}  // namespace

TexturedMesh buildTextureAtlas(const TriangleMesh& mesh, const std::vector<FrameView>& views,
                               const std::vector<int>& label, const std::function<cv::Mat3b(size_t)>& image_of,
                               const TextureAtlasOptions& options) {
  if (label.size() != mesh.faces.size()) throw InputError("texture atlas: one view per face is needed");
  std::vector<Chart> charts = chartsOf(mesh, label);
#pragma omp parallel for schedule(dynamic, 16)
  for (long c = 0; c < static_cast<long>(charts.size()); ++c) {
    placeInView(charts[c], mesh, views[charts[c].view], options.padding_px);
  }
  std::vector<cv::Size> rectangles;
  for (const Chart& chart : charts) rectangles.emplace_back(chart.width, chart.height);
  const Packing packing = packRectangles(rectangles, options.max_page_px);
  for (size_t c = 0; c < charts.size(); ++c) {
    charts[c].page = packing.placements[c].page;
    charts[c].page_x = packing.placements[c].x;
    charts[c].page_y = packing.placements[c].y;
  }
  const std::vector<cv::Size>& sizes = packing.pages;

  TexturedMesh result;
  result.charts = charts.size();
  result.padding_px = options.padding_px;
  result.pages.resize(sizes.size());
  for (size_t p = 0; p < sizes.size(); ++p) {
    result.pages[p].image = cv::Mat3b(pageSide(sizes[p].height, options.max_page_px),
                                      pageSide(sizes[p].width, options.max_page_px), cv::Vec3b(0, 0, 0));
  }
  // The faces and texture coordinates of each page, chart after chart.
  for (const Chart& chart : charts) {
    TexturePage& page = result.pages[chart.page];
    const auto first = static_cast<std::uint32_t>(page.positions.size());
    for (size_t i = 0; i < chart.vertices.size(); ++i) {
      page.positions.push_back(mesh.positions[chart.vertices[i]]);
      // Pixel centres at integers: a corner at pixel p lies at texel p - x0 + page_x + 0.5 in [0, width].
      const Eigen::Vector2d texel = chart.projected[i] - Eigen::Vector2d(chart.x0, chart.y0) +
                                    Eigen::Vector2d(chart.page_x, chart.page_y) + Eigen::Vector2d::Constant(0.5);
      page.uvs.emplace_back(static_cast<float>(texel.x() / page.image.cols), static_cast<float>(texel.y() / page.image.rows));
    }
    for (const auto& [a, b, c] : chart.corners) page.faces.push_back({first + a, first + b, first + c});
  }
  // The texels, a view's image read once for all its charts.
  std::vector<std::vector<size_t>> charts_of_view(views.size());
  for (size_t c = 0; c < charts.size(); ++c) charts_of_view[charts[c].view].push_back(c);
  long texels = 0;
#pragma omp parallel for schedule(dynamic, 1) reduction(+ : texels)
  for (long v = 0; v < static_cast<long>(views.size()); ++v) {
    if (charts_of_view[v].empty()) continue;
    const cv::Mat3b image = image_of(static_cast<size_t>(v));
    for (const size_t c : charts_of_view[v]) {
      // Charts' rectangles do not overlap: threads write apart.
      texels += fillChart(charts[c], mesh, views[v], image, options.padding_px, options.compensate,
                          result.pages[charts[c].page].image);
    }
  }
  result.texels = texels;

  // The faces no view sees, with the mesh's own colours.
  std::unordered_map<std::uint32_t, std::uint32_t> local;
  for (std::uint32_t f = 0; f < mesh.faces.size(); ++f) {
    if (label[f] != kNoView) continue;
    std::array<std::uint32_t, 3> face{};
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t vertex = mesh.faces[f][i];
      const auto [entry, inserted] = local.emplace(vertex, static_cast<std::uint32_t>(result.untextured.positions.size()));
      if (inserted) {
        result.untextured.positions.push_back(mesh.positions[vertex]);
        if (mesh.colours.size() == mesh.positions.size()) result.untextured.colours.push_back(mesh.colours[vertex]);
      }
      face[i] = entry->second;
    }
    result.untextured.faces.push_back(face);
  }
  return result;
}

}  // namespace hullmap
