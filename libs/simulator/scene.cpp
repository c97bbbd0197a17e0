// SPDX-License-Identifier: GPL-3.0-or-later
#include "simulator/scene.h"

namespace hullmap {

void Scene::writeLane(int lane, const std::optional<SurfaceSample>& sample, LaneHits& hits) {
  hits.hit[lane] = sample ? -1 : 0;
  if (!sample) return;
  hits.distance[lane] = sample->distance;
  hits.point.x[lane] = sample->point.x();
  hits.point.y[lane] = sample->point.y();
  hits.point.z[lane] = sample->point.z();
  hits.normal.x[lane] = sample->normal.x();
  hits.normal.y[lane] = sample->normal.y();
  hits.normal.z[lane] = sample->normal.z();
  for (int c = 0; c < 3; ++c) hits.albedo[c][lane] = sample->albedo[c];
}

Scene::LaneHits Scene::intersectLanes(const LaneVector3& origin, const LaneVector3& direction, LaneMask active) const {
  LaneHits hits{};
  for (int lane = 0; lane < kLanes; ++lane) {
    if (!active[lane]) continue;
    writeLane(lane,
              intersect({origin.x[lane], origin.y[lane], origin.z[lane]},
                        {direction.x[lane], direction.y[lane], direction.z[lane]}),
              hits);
  }
  return hits;
}

}  // namespace hullmap
