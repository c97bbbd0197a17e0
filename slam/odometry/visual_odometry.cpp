// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/visual_odometry.h"

#include <algorithm>
#include <stdexcept>

#include "odometry/image_shift.h"

namespace hullmap {

std::string trackingStatusName(TrackingStatus status) {
  switch (status) {
    case TrackingStatus::kTracked:
      return "tracked";
    case TrackingStatus::kRelocalised:
      return "relocalised";
    case TrackingStatus::kLost:
      return "lost";
    case TrackingStatus::kInterpolated:
      return "interpolated";
  }
  return "lost";
}

VisualOdometry::VisualOdometry(const VisualOdometryOptions& options, const RigidTransform& world_from_first)
    : options_(options), world_from_first_(world_from_first), window_(options.window) {}

std::vector<RigidTransform> VisualOdometry::framePoses() const {
  std::vector<RigidTransform> poses;
  for (const FrameReference& reference : frames_) {
    poses.push_back(keyframes_[reference.keyframe].world_from_camera * reference.keyframe_from_frame);
  }
  return poses;
}

void VisualOdometry::moveKeyframes(const std::vector<RigidTransform>& world_from_camera) {
  if (world_from_camera.size() != keyframes_.size()) {
    throw std::invalid_argument("VisualOdometry::moveKeyframes: one pose per keyframe");
  }
  for (size_t k = 0; k < keyframes_.size(); ++k) {
    keyframes_[k].world_from_camera = world_from_camera[k];
  }
}

TrackedFrame VisualOdometry::track(StereoFeatures features, const StereoRig& rig) {
  const int frame = frame_++;
  TrackedFrame result;
  result.landmarks = static_cast<int>(features.size());
  if (keyframes_.empty()) {
    result.world_from_camera = world_from_first_;
    result.keyframe = true;
    keyframes_.push_back({frame, world_from_first_, std::move(features), 0});
    frames_.push_back({0, RigidTransform{}});
    if (options_.window.keyframes >= 2) window_.add(0, world_from_first_, keyframes_.back().features, rig);
    last_pose_ = world_from_first_;
    return result;
  }
  const std::uint64_t seed = static_cast<std::uint64_t>(frame) * 0x9E3779B97F4A7C15ull;
  Keyframe& keyframe = keyframes_.back();
  MotionEstimate estimate = estimateMotion(keyframe.features, features, rig, options_.motion, seed);
  const Keyframe* reference = &keyframe;
  if (!estimate.found && previous_) {
    estimate = estimateMotion(previous_->features, features, rig, options_.motion, seed + 1);
    reference = &*previous_;
  }
  // A jump too far for the descriptors alone (a lawn-mower survey's step
  // to the next transect): matched again near where the image's shift
  // puts each landmark, against the last frame measured.
  if (!estimate.found) {
    const Keyframe& last = previous_ ? *previous_ : keyframe;
    const std::optional<ImageShift> shift = imageShift(last.features.left_image, features.left_image);
    if (shift) {
      estimate = estimateMotion(last.features, features, rig, options_.motion, seed + 2, shift);
      reference = &last;
    }
  }
  result.matches = estimate.matches;
  result.inliers = estimate.inliers;
  result.rms_px = estimate.rms_px;
  bool new_keyframe = false, new_segment = false;
  FrameReference relative{keyframes_.size() - 1, RigidTransform{}};
  if (estimate.found) {
    result.world_from_camera = reference->world_from_camera * estimate.earlier_from_later;
    relative.keyframe_from_frame =
        reference == &keyframe ? estimate.earlier_from_later
                               : frames_[reference->frame].keyframe_from_frame * estimate.earlier_from_later;
    result.status = lost_in_a_row_ > 0 ? TrackingStatus::kRelocalised : TrackingStatus::kTracked;
    lost_in_a_row_ = 0;
    // Matched only through the frame before: the keyframe is out of reach.
    if (reference == &keyframe && keyframe.first_inliers == 0) keyframe.first_inliers = estimate.inliers;
    new_keyframe = reference != &keyframe || estimate.inliers < options_.keyframe_min_inliers ||
                   estimate.inliers < options_.keyframe_overlap * keyframe.first_inliers;
  } else {
    // Predicted from the last motion, and flagged.
    result.world_from_camera = last_pose_ * last_motion_;
    result.world_from_camera.rotation.normalize();
    result.status = TrackingStatus::kLost;
    relative.keyframe_from_frame = keyframe.world_from_camera.inverse() * result.world_from_camera;
    // A new segment starts on a frame that has landmarks to track against
    // (not on one of bare paint, say).
    if (++lost_in_a_row_ >= options_.frames_lost_before_new_segment &&
        static_cast<int>(features.size()) >= options_.keyframe_min_inliers) {
      ++segment_;
      new_segment = true;
      lost_in_a_row_ = 0;
      new_keyframe = true;
    }
  }
  result.segment = segment_;
  last_motion_ = last_pose_.inverse() * result.world_from_camera;
  last_pose_ = result.world_from_camera;
  if (new_keyframe) {
    result.keyframe = true;
    // A keyframe's images are needed while frames are tracked against it
    // (6 MB at 1024 x 768); its landmarks stay for the map.
    keyframe.features.left_image.release();
    keyframe.features.right_image.release();
    keyframes_.push_back({frame, result.world_from_camera, std::move(features), 0});
    relative = {keyframes_.size() - 1, RigidTransform{}};
    previous_.reset();
    if (new_segment) window_.clear();  // nothing measured ties the segments together
    if (options_.window.keyframes >= 2) {
      result.adjustment = window_.add(static_cast<int>(keyframes_.size() - 1), result.world_from_camera,
                                      keyframes_.back().features, rig);
      for (const auto& [id, pose] : window_.poses()) keyframes_[static_cast<size_t>(id)].world_from_camera = pose;
      result.world_from_camera = keyframes_.back().world_from_camera;
      last_pose_ = result.world_from_camera;
    }
  } else if (estimate.found) {
    previous_ = Keyframe{frame, result.world_from_camera, std::move(features), 0};
  } else {
    previous_.reset();  // a predicted pose is nothing to measure the next frame from
  }
  frames_.push_back(relative);
  return result;
}

}  // namespace hullmap
