// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "coverage/face_coverage.h"
#include "coverage/surface_frame.h"

namespace hullmap {

// How well a cell of the unrolled hull was seen: by the best face that
// covers it.
enum class CellState : unsigned char { kNoSurface = 0, kUnseen = 1, kSeen = 2, kSeenWell = 3 };

// The mesh unrolled into square cells of surface coordinates (surface_frame.h),
// columns along and rows down, over the bounding rectangle of the seen
// faces and of the images' footprints on the hull where known: the
// surveyed area. Each cell holds the best of the faces that cover it
// (their corners' surface coordinates filled as triangles), and how many
// images' footprints hold it.
struct CoverageMap {
  Eigen::Vector2d low;  // surface coordinates of the corner of cell (0, 0)
  double cell_m = 0.01;
  cv::Mat1b state;      // CellState
  cv::Mat1w views;      // the most views of any face covering the cell
  cv::Mat1f gsd_m;      // the finest ground sample distance; NaN where unseen
  cv::Mat1w imaged;     // the views whose image holds the cell (image_footprints.h); empty where unknown

  Eigen::Vector2d cellCentre(int row, int column) const {
    return low + cell_m * Eigen::Vector2d(column + 0.5, row + 0.5);
  }
};

// The map at `cell_m`, or coarser where the surveyed area would need more
// than `max_cells` cells; `surface` holds the mesh's vertices located
// (SurfaceFrame::locate), `footprints` the views' image footprints (none:
// the hull is not known). An empty map where no face is seen.
CoverageMap unrollCoverage(const TriangleMesh& mesh, const std::vector<FaceCoverage>& coverage,
                           const std::vector<Eigen::Vector2d>& surface,
                           const std::vector<std::vector<Eigen::Vector2d>>& footprints, double cell_m = 0.01,
                           double max_cells = 16e6);

// A connected region (4-neighbours) of the surveyed area's cells that are
// not seen, or not seen well: where to send the vehicle back.
struct CoverageGap {
  int number = 0;  // 1 for the largest
  double area_m2 = 0;
  double area_imaged_m2 = 0;          // of it, held by some image's footprint (where known)
  Eigen::Vector2d centre, low, high;  // surface coordinates, metres
  Eigen::Vector2d inside;             // the gap's cell nearest its centre (a ring's centre lies outside it)
  int region = 0;                     // SurfaceFrame's region at the centre
};
struct CoverageGaps {
  std::vector<CoverageGap> gaps;  // largest first
  cv::Mat1i label;                // per cell: its gap's number, 0 outside gaps
};
// The gaps of cells whose state is below `wanted` (kSeen: unseen, kSeenWell:
// not seen well).
CoverageGaps findGaps(const CoverageMap& map, CellState wanted, const SurfaceFrame& frame);
// The gaps of cells that no image's footprint holds: what only another
// dive can show. None where the footprints are not known.
CoverageGaps findGapsNotImaged(const CoverageMap& map, const SurfaceFrame& frame);

}  // namespace hullmap
