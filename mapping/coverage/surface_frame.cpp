// SPDX-License-Identifier: GPL-3.0-or-later
#include "coverage/surface_frame.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace hullmap {
namespace {

// The open hull's 1 m square holding a point; a point just off the ends
// (noise in a mesh) in the first or last square.
int squareRegion(const Eigen::Vector2d& surface) {
  const int along = static_cast<int>(std::clamp(std::floor(surface.x()), 0.0, 9999.0));
  const int down = static_cast<int>(std::clamp(std::floor(surface.y()), 0.0, 99.0));
  return 1 + 100 * along + down;
}

// The square of 1 m that open-hull region `region` is: its lowest corner
// (along, down), in metres; squareRegion's inverse.
Eigen::Vector2i squareCorner(int region) { return {(region - 1) / 100, (region - 1) % 100}; }

// The area two rectangles [x0, x1) x [s0, s1) share.
double overlap(double ax0, double ax1, double as0, double as1, double bx0, double bx1, double bs0, double bs1) {
  return std::max(0.0, std::min(ax1, bx1) - std::max(ax0, bx0)) * std::max(0.0, std::min(as1, bs1) - std::max(as0, bs0));
}

}  // namespace

SurfaceFrame SurfaceFrame::ofHull(const HullDescription& hull) {
  SurfaceFrame frame;
  frame.hull_ = hull;
  return frame;
}

SurfaceFrame SurfaceFrame::unrolled(const TriangleMesh& mesh) {
  SurfaceFrame frame;
  if (mesh.positions.empty()) return frame;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3f& p : mesh.positions) mean += p.cast<double>();
  mean /= static_cast<double>(mesh.positions.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3f& p : mesh.positions) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);  // eigenvalues ascending
  frame.along_ = solver.eigenvectors().col(2);
  frame.down_ = solver.eigenvectors().col(1);
  // From the lowest corner, so that both coordinates start at 0.
  double low_u = INFINITY, low_v = INFINITY;
  for (const Eigen::Vector3f& p : mesh.positions) {
    const Eigen::Vector3d d = p.cast<double>() - mean;
    low_u = std::min(low_u, d.dot(frame.along_));
    low_v = std::min(low_v, d.dot(frame.down_));
  }
  frame.origin_ = mean + low_u * frame.along_ + low_v * frame.down_;
  return frame;
}

Eigen::Vector2d SurfaceFrame::locate(const Eigen::Vector3d& world) const {
  if (hull_) {
    const SurfaceLocation location = locateOnHull(hull_->form, world);
    return {location.x, location.s};
  }
  const Eigen::Vector3d d = world - origin_;
  return {d.dot(along_), d.dot(down_)};
}

std::vector<Eigen::Vector2d> SurfaceFrame::locate(const TriangleMesh& mesh) const {
  std::vector<Eigen::Vector2d> surface(mesh.positions.size());
  for (size_t i = 0; i < surface.size(); ++i) surface[i] = locate(mesh.positions[i].cast<double>());
  return surface;
}

int SurfaceFrame::regionAt(const Eigen::Vector2d& surface) const {
  if (hull_) {
    for (size_t k = 0; k < hull_->niche_areas.size(); ++k) {
      if (hull_->niche_areas[k].contains(surface.x(), surface.y())) return -static_cast<int>(k);
    }
  }
  return squareRegion(surface);
}

std::string SurfaceFrame::regionName(int region) const {
  if (isNicheArea(region)) return hull_->niche_areas.at(-region).name;
  const Eigen::Vector2i corner = squareCorner(region);
  const int along = corner.x(), down = corner.y();
  std::ostringstream name;
  name << alongName() << " " << along << "-" << along + 1 << " m, " << downName() << " " << down << "-" << down + 1
       << " m";
  return name.str();
}

std::string SurfaceFrame::regionPart(int region) const {
  if (!hull_) return "";
  if (isNicheArea(region)) return "niche area";
  // A square is named by the part its middle lies on.
  const double s = squareCorner(region).y() + 0.5;
  if (s < hull_->form.sideLength()) return "side";
  if (s < hull_->form.sideLength() + hull_->form.bilgeLength()) return "bilge";
  return "bottom";
}

std::optional<double> SurfaceFrame::regionArea(int region) const {
  if (!hull_) return std::nullopt;
  const double length = hull_->form.length_m, section = hull_->form.sectionLength();
  if (isNicheArea(region)) {
    const NicheArea& niche = hull_->niche_areas.at(-region);
    return overlap(niche.x_start_m, niche.x_end_m, niche.s_start_m, niche.s_end_m, 0, length, 0, section);
  }
  const Eigen::Vector2i corner = squareCorner(region);
  const double x0 = corner.x(), s0 = corner.y();
  double area = overlap(x0, x0 + 1, s0, s0 + 1, 0, length, 0, section);
  for (const NicheArea& niche : hull_->niche_areas) {
    area -= overlap(x0, x0 + 1, s0, s0 + 1, std::max(niche.x_start_m, 0.0), std::min(niche.x_end_m, length),
                    std::max(niche.s_start_m, 0.0), std::min(niche.s_end_m, section));
  }
  return area;
}

nlohmann::json SurfaceFrame::parameters() const {
  if (!hull_) {
    const auto vector = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
    return {{"kind", "unrolled"}, {"origin", vector(origin_)}, {"along", vector(along_)}, {"down", vector(down_)}};
  }
  nlohmann::json niche_areas = nlohmann::json::array();
  for (const NicheArea& area : hull_->niche_areas) {
    niche_areas.push_back(
        {{"name", area.name}, {"x_m", {area.x_start_m, area.x_end_m}}, {"s_m", {area.s_start_m, area.s_end_m}}});
  }
  const HullForm& form = hull_->form;
  return {{"kind", "hull"},
          {"length_m", form.length_m},
          {"half_beam_m", form.half_beam_m},
          {"draft_m", form.draft_m},
          {"bilge_radius_m", form.bilge_radius_m},
          {"niche_areas", niche_areas}};
}

std::vector<double> unrolledFaceAreas(const TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& surface) {
  std::vector<double> areas(mesh.faces.size());
  double total = 0;
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& [a, b, c] = mesh.faces[f];
    const Eigen::Vector2d e1 = surface[b] - surface[a], e2 = surface[c] - surface[a];
    areas[f] = 0.5 * (e1.x() * e2.y() - e1.y() * e2.x());
    total += areas[f];
  }
  if (total < 0) {
    for (double& area : areas) area = -area;
  }
  return areas;
}

}  // namespace hullmap
