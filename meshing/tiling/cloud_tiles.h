// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

namespace hullmap {

// A cube of the world and the points meshed with it. The tile owns the
// faces whose centroids lie in its cube (`core`); it also holds the points
// within the overlap round the cube, so that the faces it owns near its
// faces are built from the same neighbourhoods as its neighbour's.
struct CloudTile {
  Eigen::AlignedBox3f core;
  std::vector<std::uint32_t> points;  // indices into the cloud, ascending
};

// The cloud cut into cubes of side `tile_m` on a grid fixed to the world's
// origin, each with the points within `overlap_m` of it. Only cubes that
// hold a point are returned, in the order of their grid coordinates.
std::vector<CloudTile> cutIntoTiles(const std::vector<Eigen::Vector3f>& points, double tile_m, double overlap_m);

}  // namespace hullmap
