// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/keyframe_window.h"

#include <algorithm>
#include <chrono>
#include <map>

namespace hullmap {
void KeyframeWindow::sight(const Landmark& landmark, const Entry& from, const Entry& to, const StereoRig& rig,
                           std::vector<Sighting>& sightings) const {
  const Eigen::Vector3d in_left = to.world_from_camera.inverse() * landmark.world;
  for (int side = 0; side < 2; ++side) {
    const std::optional<Eigen::Vector2d> guess = rig.camera(side).project(rig.inCamera(side, in_left), Channel::kGreen);
    if (!guess) continue;
    const std::optional<Eigen::Vector2d> found =
        alignPatch(from.image[side], landmark.pixel[side], to.image[side], *guess, options_.alignment);
    if (found) sightings.push_back({to.id, side, *found});
  }
}

BundleAdjustmentSummary KeyframeWindow::add(int id, const RigidTransform& world_from_camera,
                                            const StereoFeatures& features, const StereoRig& rig) {
  const auto start = std::chrono::steady_clock::now();
  Entry entry{id, world_from_camera, {features.left_image, features.right_image}, {}};
  for (const size_t i : bestLandmarkPerCell(features, options_.cell_px)) {
    entry.landmarks.push_back(
        {{features.left_pixels[i], features.right_pixels[i]}, world_from_camera * features.points[i], {}});
  }
  window_.push_back(std::move(entry));
  if (static_cast<int>(window_.size()) > options_.keyframes) {
    const int gone = window_.front().id;
    window_.pop_front();
    for (Entry& kept : window_) {
      for (Landmark& landmark : kept.landmarks) {
        auto& seen = landmark.elsewhere;
        seen.erase(std::remove_if(seen.begin(), seen.end(), [gone](const Sighting& s) { return s.keyframe_id == gone; }),
                   seen.end());
      }
    }
  }
  lookForOthers(window_.back(), rig);
  BundleAdjustmentSummary summary = adjust(rig);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

void KeyframeWindow::lookForOthers(Entry& latest, const StereoRig& rig) {
  for (Entry& other : window_) {
    if (&other == &latest) continue;
    std::vector<Landmark>& theirs = other.landmarks;
#pragma omp parallel for schedule(dynamic, 16)
    for (size_t i = 0; i < theirs.size(); ++i) sight(theirs[i], other, latest, rig, theirs[i].elsewhere);
  }
  std::vector<Landmark>& ours = latest.landmarks;
#pragma omp parallel for schedule(dynamic, 16)
  for (size_t i = 0; i < ours.size(); ++i) {
    for (const Entry& other : window_) {
      if (&other != &latest) sight(ours[i], latest, other, rig, ours[i].elsewhere);
    }
  }
}

BundleAdjustmentSummary KeyframeWindow::adjust(const StereoRig& rig) {
  if (window_.size() < 2) return {};
  std::vector<BundleKeyframe> keyframes;
  std::map<int, int> index_of;
  for (size_t k = 0; k < window_.size(); ++k) {
    keyframes.push_back({window_[k].world_from_camera, k == 0});
    index_of[window_[k].id] = static_cast<int>(k);
  }
  // Only landmarks seen in another keyframe tie poses together.
  std::vector<BundleLandmark> landmarks;
  std::vector<Landmark*> sources;
  for (size_t k = 0; k < window_.size(); ++k) {
    for (Landmark& landmark : window_[k].landmarks) {
      if (landmark.elsewhere.empty()) continue;
      BundleLandmark problem{landmark.world, {{static_cast<int>(k), 0, landmark.pixel[0], std::nullopt},
                                              {static_cast<int>(k), 1, landmark.pixel[1], std::nullopt}}};
      for (const Sighting& s : landmark.elsewhere) {
        problem.observations.push_back({index_of.at(s.keyframe_id), s.side, s.pixel, std::nullopt});
      }
      landmarks.push_back(std::move(problem));
      sources.push_back(&landmark);
    }
  }
  const BundleAdjustmentSummary summary = adjustBundle(keyframes, landmarks, rig, options_.adjustment);
  for (size_t k = 0; k < window_.size(); ++k) window_[k].world_from_camera = keyframes[k].world_from_camera;
  // The adjusted points, and the sightings that still disagree dropped:
  // all of a landmark's where its own keyframe no longer agrees. A
  // landmark's observations are its own two, then its sightings in order.
  auto agrees = [this](const BundleObservation& o) {
    return o.error_after_px && *o.error_after_px <= options_.max_error_px;
  };
  for (size_t j = 0; j < landmarks.size(); ++j) {
    Landmark& landmark = *sources[j];
    const std::vector<BundleObservation>& observed = landmarks[j].observations;
    landmark.world = landmarks[j].world;
    const bool own_agrees = agrees(observed[0]) && agrees(observed[1]);
    std::vector<Sighting> kept;
    for (size_t i = 0; i < landmark.elsewhere.size(); ++i) {
      if (own_agrees && agrees(observed[2 + i])) kept.push_back(landmark.elsewhere[i]);
    }
    landmark.elsewhere = std::move(kept);
  }
  return summary;
}

std::vector<std::pair<int, RigidTransform>> KeyframeWindow::poses() const {
  std::vector<std::pair<int, RigidTransform>> result;
  for (const Entry& entry : window_) result.emplace_back(entry.id, entry.world_from_camera);
  return result;
}

}  // namespace hullmap
