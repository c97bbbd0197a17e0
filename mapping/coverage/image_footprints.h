// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <vector>

#include "geometry/frame_views.h"
#include "simulator/hull_form.h"

namespace hullmap {

// Where each view's image lies on a known hull's moulded surface: the
// water rays of the pixels round the image's border, through the exact
// model, met with the hull (simulator/hull_form.h), as a polygon in
// surface coordinates (x, s). What the images hold, mesh or no mesh: where
// stereo or fusion found too little to reconstruct (the survey's rim,
// seen by one camera or too few frames), the images still show the hull
// to a reviewer. The relief's parallax (millimetres) is neglected. Views
// whose rays mostly miss the hull give no polygon (an empty one).
std::vector<std::vector<Eigen::Vector2d>> imageFootprints(const HullForm& hull, const std::vector<FrameView>& views);

}  // namespace hullmap
