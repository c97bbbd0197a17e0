// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/depth_points.h"

#include <chrono>

#include "core/error.h"
#include "core/output_check.h"
#include "core/progress.h"
#include "dataset/fused_cloud.h"
#include "fusion/dive_frames.h"

namespace hullmap {

DepthPointsSummary writeDepthPoints(const DepthPointsOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.stride < 1) throw InputError("--stride must be at least 1");
  const DiveFrames dive(options.dive, options.depth_folder, options.poses);
  checkNewFile(options.output);
  FusedCloudWriter writer(options.output, {"hullmap depth points (unfused): world frame, metres; normal: towards the camera",
                                           "dive " + options.dive + ", poses " + options.poses});
  DepthPointsSummary summary;
  summary.frames = dive.size();
  Progress progress("points: frames", static_cast<long>(dive.size()));
  for (size_t k = 0; k < dive.size(); ++k) {
    const FusionFrame frame = dive.complete(k);
    const Eigen::Vector3f camera_centre = frame.world_from_camera.translation.cast<float>();
    std::vector<FusedPoint> points;
    for (int v = 0; v < frame.depth.rows; v += options.stride) {
      for (int u = 0; u < frame.depth.cols; u += options.stride) {
        const std::optional<Eigen::Vector3f> in_camera = frame.cameraPoint(u, v);
        if (!in_camera) continue;
        FusedPoint point;
        point.position = (frame.world_from_camera * in_camera->cast<double>()).cast<float>();
        point.normal = (camera_centre - point.position).normalized();
        const cv::Vec3b bgr = frame.colour(v, u);
        point.rgb = {bgr[2], bgr[1], bgr[0]};
        point.confidence = frame.confidence(v, u);
        point.views = 1;
        points.push_back(point);
      }
    }
    writer.append(points);
    progress.advance();
  }
  progress.finish();
  if (writer.pointsWritten() == 0) throw InputError(options.depth_folder + ": no valid depth pixel: nothing to write");
  writer.finish();
  summary.points = static_cast<long>(writer.pointsWritten());
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace hullmap
