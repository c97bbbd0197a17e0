// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

namespace hullmap {

struct MeshCleanupOptions {
  double min_component_m2 = 1e-4;   // connected pieces smaller than this are removed (1 cm^2)
  double fill_holes_m = 0.05;       // holes whose boundary spans at most this are filled
  double max_error_m = 0.0005;      // the decimation's bound on the distance a collapse moves the surface
};

// A mesh whose vertices are numbered as the points it was built from
// (`source` < 0: a vertex added to fill a hole).
struct CleanMesh {
  std::vector<Eigen::Vector3f> positions;
  std::vector<std::int64_t> source;
  std::vector<std::array<std::uint32_t, 3>> faces;
};

struct MeshCleanupCounts {
  long faces_in = 0;
  long faces_not_manifold = 0;  // refused: they would make an edge with three faces
  long faces_degenerate = 0;
  long components_removed = 0;
  long holes_filled = 0;
  long faces_out = 0;
};

// OpenMesh cleanup of a reconstructed surface: faces that would break the
// mesh's manifoldness refused, degenerate faces (zero area) removed, and
// connected components smaller than min_component_m2; holes filled where
// their boundary loop's largest extent is at most fill_holes_m (the real
// boundaries, the edges of what was seen and a sea chest's rim, are far
// longer and stay); then decimation by quadric error metrics (Garland and
// Heckbert 1997, OpenMesh's ModQuadricT) bounded by max_error_m, with
// normal flips refused and the boundaries kept where they are, so that
// flat plates get large triangles and barnacles keep theirs. max_error_m 0: no decimation.
CleanMesh cleanMesh(const std::vector<Eigen::Vector3f>& points, const std::vector<std::array<std::uint32_t, 3>>& faces,
                    const MeshCleanupOptions& options, MeshCleanupCounts& counts);

}  // namespace hullmap
