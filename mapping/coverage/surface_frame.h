// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "coverage/hull_description.h"
#include "dataset/triangle_mesh.h"

namespace hullmap {

// Where a point lies on the hull, in the two coordinates a reviewer finds
// it by, metres, and the region of the hull it belongs to.
//
// Where the hull is known (the poses' world frame is the hull's, as the
// simulator's and a navigation system's are), the coordinates are x along
// the ship and s down the section from the waterline (simulator/
// hull_form.h), and the regions are the niche areas and, elsewhere, the
// squares of 1 m in (x, s): region 1 + 100 floor(x) + floor(s), as the
// simulator numbers its ground truth; niche area k is region -k (so the
// first, a sea chest, is 0 as in the simulator).
//
// Otherwise they are the mesh's own unrolled coordinates: u along its
// longest principal axis and v along the second, from the mesh's lowest
// corner (a projection onto the plane the mesh spans most, which a strake
// of flat side or bottom is), and the regions are squares of 1 m in (u, v).
class SurfaceFrame {
 public:
  static SurfaceFrame ofHull(const HullDescription& hull);
  static SurfaceFrame unrolled(const TriangleMesh& mesh);

  bool hullKnown() const { return hull_.has_value(); }
  // The names of the two coordinates: "x" and "s", or "u" and "v".
  const char* alongName() const { return hullKnown() ? "x" : "u"; }
  const char* downName() const { return hullKnown() ? "s" : "v"; }

  Eigen::Vector2d locate(const Eigen::Vector3d& world) const;
  // Every vertex of a mesh located.
  std::vector<Eigen::Vector2d> locate(const TriangleMesh& mesh) const;

  int regionAt(const Eigen::Vector2d& surface) const;
  bool isNicheArea(int region) const { return hullKnown() && region <= 0; }
  // "x 9-10 m, s 1-2 m", "sea chest", "u 0-1 m, v 2-3 m".
  std::string regionName(int region) const;
  // The part of the section: "side", "bilge", "bottom" or "niche area";
  // empty where the hull is not known.
  std::string regionPart(int region) const;
  // A region's whole area on a known hull, m^2: a niche area's rectangle,
  // or the square within the hull's length and section less the niche
  // areas in it; none where the hull is not known (the mesh's squares
  // have no extent but the mesh's).
  std::optional<double> regionArea(int region) const;

  // What locate() and regionAt() work from, as JSON, for a review page to
  // place a point picked on the model: the hull's section and niche
  // areas, or the unrolled plane's origin and axes.
  nlohmann::json parameters() const;

 private:
  std::optional<HullDescription> hull_;
  // The unrolled frame: the plane's origin and its two axes.
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d along_ = Eigen::Vector3d::UnitX(), down_ = Eigen::Vector3d::UnitY();
};

// The area each face covers in surface coordinates, m^2: on a known hull
// the moulded hull's area beneath it (x and s are lengths along the
// surface), so that a barnacle counts for its footprint and not for its
// sides, and areas add up to what a ship's owner calls hull area. Signed
// by the face's winding, positive for the mesh's prevailing one, so that
// where a noisy mesh folds over, the fold's faces cancel the area they
// cover twice.
std::vector<double> unrolledFaceAreas(const TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& surface);

}  // namespace hullmap
