// SPDX-License-Identifier: GPL-3.0-or-later
#include "fusion/dive_frames.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "camera/media_groups.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/depth_map_file.h"
#include "dataset/trajectory.h"

namespace hullmap {
namespace {

// A pose belongs to a frame when their times differ by less than this: a
// tenth of the time between frames at 100 frames a second.
constexpr double kPoseTimeTolerance = 1e-3;

std::vector<RigidTransform> posesOfFrames(const LoadedDive& loaded, const std::string& path) {
  const std::vector<StampedPose> poses = parseTum(readFile(path), path);
  std::vector<RigidTransform> world_from_camera;
  std::string missing;
  size_t missing_count = 0;
  for (size_t k = 0; k < loaded.dive.frames.size(); ++k) {
    const double t = loaded.dive.frames[k].timestamp_s;
    const auto after = std::lower_bound(poses.begin(), poses.end(), t,
                                        [](const StampedPose& pose, double time) { return pose.timestamp_s < time; });
    const StampedPose* nearest = nullptr;
    for (auto candidate : {after, after == poses.begin() ? after : after - 1}) {
      if (candidate == poses.end()) continue;
      if (!nearest || std::abs(candidate->timestamp_s - t) < std::abs(nearest->timestamp_s - t)) nearest = &*candidate;
    }
    if (!nearest || std::abs(nearest->timestamp_s - t) > kPoseTimeTolerance) {
      if (missing_count++ < 10) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
      continue;
    }
    const RigidTransform& pose = nearest->world_from_camera;
    if (!pose.translation.allFinite() || !pose.rotation.coeffs().allFinite()) {
      throw InputError(path + ": the pose of frame " + std::to_string(k) + " is not finite");
    }
    world_from_camera.push_back(pose);
  }
  if (missing_count > 0) {
    throw InputError(path + ": no pose within 1 ms of " + std::to_string(missing_count) + " of the dive's " +
                     std::to_string(loaded.dive.frames.size()) + " frames (frames " + missing +
                     (missing_count > 10 ? ", ..." : "") + ")");
  }
  return world_from_camera;
}

// Every frame's depth and confidence map exists; InputError listing those missing.
void checkDepthMapsPresent(const std::string& folder, size_t frames) {
  std::string missing;
  size_t count = 0;
  for (size_t k = 0; k < frames; ++k) {
    const std::string stem = depthMapStem(folder, k);
    for (const std::string& path : {stem + ".tiff", stem + "_confidence.tiff"}) {
      std::FILE* file = std::fopen(path.c_str(), "rb");
      if (file) {
        std::fclose(file);
        continue;
      }
      if (count++ < 10) missing += "\n  " + path;
    }
  }
  if (count > 0) {
    throw InputError(folder + ": " + std::to_string(count) + " depth or confidence maps missing (run `hullmap stereo` "
                     "for their frames):" + missing + (count > 10 ? "\n  ..." : ""));
  }
}

// The left image of a frame as 8-bit BGR: Bayer raw demosaiced, grey repeated.
cv::Mat3b colourImage(const LoadedDive& loaded, size_t frame) {
  cv::Mat raw = loaded.readImage(frame, true);
  if (raw.depth() == CV_16U) raw.convertTo(raw, CV_8U, 1.0 / 257);
  cv::Mat3b colour;
  switch (loaded.dive.encoding) {
    case ImageEncoding::kRgb: colour = raw; break;
    case ImageEncoding::kMono: cv::cvtColor(raw, colour, cv::COLOR_GRAY2BGR); break;
    case ImageEncoding::kBayerRggb: cv::cvtColor(raw, colour, cv::COLOR_BayerRGGB2BGR); break;
    case ImageEncoding::kBayerBggr: cv::cvtColor(raw, colour, cv::COLOR_BayerBGGR2BGR); break;
    case ImageEncoding::kBayerGrbg: cv::cvtColor(raw, colour, cv::COLOR_BayerGRBG2BGR); break;
    case ImageEncoding::kBayerGbrg: cv::cvtColor(raw, colour, cv::COLOR_BayerGBRG2BGR); break;
  }
  return colour;
}

}  // namespace

DiveFrames::DiveFrames(const std::string& dive, const std::string& depth_folder, const std::string& poses)
    : loaded_(loadDive(dive)), depth_folder_(depth_folder) {
  const size_t frame_count = loaded_.dive.frames.size();
  poses_ = posesOfFrames(loaded_, poses);
  checkDepthMapsPresent(depth_folder, frame_count);
  std::vector<Media> media;
  for (size_t k = 0; k < frame_count; ++k) {
    const std::optional<Media> water = loaded_.mediaAt(k, nullptr);
    media.push_back(water ? *water : loaded_.rig.left.media());
  }
  camera_of_.resize(frame_count);
  rays_of_.resize(frame_count);
  for (const std::vector<size_t>& group : groupByWater(media, kSharedModelIndexTolerance)) {
    auto camera = std::make_shared<const RefractiveCamera>(
        loaded_.optics ? withMedia(loaded_.rig, media[group.front()]).left : loaded_.rig.left);
    auto rays = std::make_shared<const PixelRays>(*camera, Channel::kGreen);
    for (size_t k : group) {
      camera_of_[k] = camera;
      rays_of_[k] = rays;
    }
  }
}

FusionFrame DiveFrames::withDepth(size_t k) const {
  const ImageSize& size = loaded_.rig.left.imageSize();
  FusionFrame frame;
  frame.world_from_camera = poses_[k];
  frame.camera_from_world = poses_[k].inverse();
  frame.camera = camera_of_[k];
  frame.rays = rays_of_[k];
  frame.depth = readDepthMapFile(depthMapStem(depth_folder_, k) + ".tiff", size.width, size.height);
  return frame;
}

FusionFrame DiveFrames::complete(size_t k) const {
  const ImageSize& size = loaded_.rig.left.imageSize();
  FusionFrame frame = withDepth(k);
  frame.confidence =
      readDepthMapFile(depthMapStem(depth_folder_, k) + "_confidence.tiff", size.width, size.height);
  frame.colour = colourImage(loaded_, k);
  return frame;
}

}  // namespace hullmap
