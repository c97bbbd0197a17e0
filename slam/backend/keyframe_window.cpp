// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/keyframe_window.h"

#include <chrono>
#include <map>

namespace hullmap {
void KeyframeWindow::sight(const Landmark& landmark, const Entry& from, const Entry& to, const StereoRig& rig,
                           std::vector<KeyframeSighting>& sightings) const {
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
        {i, {features.left_pixels[i], features.right_pixels[i]}, world_from_camera * features.points[i], {}});
  }
  window_.push_back(std::move(entry));
  if (static_cast<int>(window_.size()) > options_.keyframes) {
    keepTracksOf(window_.front());
    window_.pop_front();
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

void KeyframeWindow::keepTracksOf(const Entry& leaving) {
  for (const Landmark& landmark : leaving.landmarks) {
    if (!landmark.elsewhere.empty()) kept_tracks_.push_back({leaving.id, landmark.feature, landmark.elsewhere});
  }
}

void KeyframeWindow::clear() {
  for (const Entry& entry : window_) keepTracksOf(entry);
  window_.clear();
}

std::vector<LandmarkTrack> KeyframeWindow::tracks() const {
  std::vector<LandmarkTrack> all = kept_tracks_;
  for (const Entry& entry : window_) {
    for (const Landmark& landmark : entry.landmarks) {
      if (!landmark.elsewhere.empty()) all.push_back({entry.id, landmark.feature, landmark.elsewhere});
    }
  }
  return all;
}

BundleAdjustmentSummary KeyframeWindow::adjust(const StereoRig& rig) {
  if (window_.size() < 2) return {};
  std::vector<BundleKeyframe> keyframes;
  std::map<int, int> index_of;
  for (size_t k = 0; k < window_.size(); ++k) {
    keyframes.push_back({window_[k].world_from_camera, k == 0});
    index_of[window_[k].id] = static_cast<int>(k);
  }
  // Only landmarks seen in another keyframe of the window tie its poses
  // together; sightings in keyframes gone from it stay as they were.
  std::vector<BundleLandmark> landmarks;
  std::vector<Landmark*> sources;
  std::vector<std::vector<size_t>> in_window;  // of each problem landmark: which of its sightings
  for (size_t k = 0; k < window_.size(); ++k) {
    for (Landmark& landmark : window_[k].landmarks) {
      BundleLandmark problem{landmark.world, {{static_cast<int>(k), 0, landmark.pixel[0], std::nullopt},
                                              {static_cast<int>(k), 1, landmark.pixel[1], std::nullopt}}};
      std::vector<size_t> used;
      for (size_t i = 0; i < landmark.elsewhere.size(); ++i) {
        const KeyframeSighting& s = landmark.elsewhere[i];
        const auto found = index_of.find(s.keyframe);
        if (found == index_of.end()) continue;
        problem.observations.push_back({found->second, s.side, s.pixel, std::nullopt});
        used.push_back(i);
      }
      if (used.empty()) continue;
      landmarks.push_back(std::move(problem));
      sources.push_back(&landmark);
      in_window.push_back(std::move(used));
    }
  }
  const BundleAdjustmentSummary summary = adjustBundle(keyframes, landmarks, rig, options_.adjustment);
  for (size_t k = 0; k < window_.size(); ++k) window_[k].world_from_camera = keyframes[k].world_from_camera;
  // The adjusted points, and the sightings that still disagree dropped:
  // all of a landmark's where its own keyframe no longer agrees. A
  // landmark's observations are its own two, then its sightings in the
  // window in order.
  auto agrees = [this](const BundleObservation& o) { return agreesWithin(o, options_.max_error_px); };
  for (size_t j = 0; j < landmarks.size(); ++j) {
    Landmark& landmark = *sources[j];
    const std::vector<BundleObservation>& observed = landmarks[j].observations;
    landmark.world = landmarks[j].world;
    const bool own_agrees = agrees(observed[0]) && agrees(observed[1]);
    std::vector<KeyframeSighting> kept;
    size_t next_used = 0;
    for (size_t i = 0; i < landmark.elsewhere.size(); ++i) {
      const bool adjusted = next_used < in_window[j].size() && in_window[j][next_used] == i;
      const bool keep = own_agrees && (!adjusted || agrees(observed[2 + next_used]));
      if (adjusted) ++next_used;
      if (keep) kept.push_back(landmark.elsewhere[i]);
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
