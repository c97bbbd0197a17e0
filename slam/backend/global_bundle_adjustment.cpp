// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/global_bundle_adjustment.h"

#include <chrono>
#include <map>
#include <stdexcept>
#include <utility>

#include "core/disjoint_sets.h"

namespace hullmap {
namespace {

// A landmark's sightings, by the keyframe and the feature it is.
using SightingsOfLandmark = std::map<std::pair<int, size_t>, std::vector<KeyframeSighting>>;

// One landmark per (keyframe, feature), with the sightings of every track
// that names it, each keyframe's image once.
SightingsOfLandmark mergedTracks(const std::vector<LandmarkTrack>& tracks, size_t keyframes) {
  SightingsOfLandmark merged;
  for (const LandmarkTrack& track : tracks) {
    if (track.keyframe < 0 || static_cast<size_t>(track.keyframe) >= keyframes) {
      throw std::invalid_argument("adjustWholeDive: a track names a keyframe that does not exist");
    }
    std::vector<KeyframeSighting>& sightings = merged[{track.keyframe, track.feature}];
    for (const KeyframeSighting& s : track.sightings) {
      if (s.keyframe == track.keyframe || s.keyframe < 0 || static_cast<size_t>(s.keyframe) >= keyframes) continue;
      bool known = false;
      for (const KeyframeSighting& other : sightings) known = known || (other.keyframe == s.keyframe && other.side == s.side);
      if (!known) sightings.push_back(s);
    }
  }
  return merged;
}

// The problem's landmarks, the first two observations of each its own.
std::vector<BundleLandmark> problemLandmarks(const std::vector<GlobalKeyframe>& keyframes,
                                             const SightingsOfLandmark& merged) {
  std::vector<BundleLandmark> landmarks;
  for (const auto& [key, sightings] : merged) {
    if (sightings.empty()) continue;
    const GlobalKeyframe& own = keyframes[static_cast<size_t>(key.first)];
    const StereoFeatures& features = *own.features;
    if (key.second >= features.size()) {
      throw std::invalid_argument("adjustWholeDive: a track names a feature its keyframe does not have");
    }
    BundleLandmark landmark{own.world_from_camera * features.points[key.second],
                            {{key.first, 0, features.left_pixels[key.second], std::nullopt},
                             {key.first, 1, features.right_pixels[key.second], std::nullopt}}};
    for (const KeyframeSighting& s : sightings) landmark.observations.push_back({s.keyframe, s.side, s.pixel, std::nullopt});
    landmarks.push_back(std::move(landmark));
  }
  return landmarks;
}

// The observations within `max_error_px` after a solve; none of a
// landmark's where one of its own two is off, and no landmark left with
// its own two alone.
int dropDisagreeing(std::vector<BundleLandmark>& landmarks, double max_error_px) {
  int dropped = 0;
  std::vector<BundleLandmark> kept;
  auto agrees = [max_error_px](const BundleObservation& o) { return agreesWithin(o, max_error_px); };
  for (BundleLandmark& landmark : landmarks) {
    const size_t before = landmark.observations.size();
    if (agrees(landmark.observations[0]) && agrees(landmark.observations[1])) {
      std::vector<BundleObservation> observations(landmark.observations.begin(), landmark.observations.begin() + 2);
      for (size_t i = 2; i < landmark.observations.size(); ++i) {
        if (agrees(landmark.observations[i])) observations.push_back(landmark.observations[i]);
      }
      landmark.observations = std::move(observations);
    } else {
      landmark.observations.clear();
    }
    if (landmark.observations.size() > 2) {
      dropped += static_cast<int>(before - landmark.observations.size());
      kept.push_back(std::move(landmark));
    } else {
      dropped += static_cast<int>(before);
    }
  }
  landmarks = std::move(kept);
  return dropped;
}

// Holds the gauge of the problem its landmarks make: the first keyframe of
// each group they tie together is fixed (a keyframe they tie to no other
// is not in the problem: it keeps its pose). Counts into `report`.
void holdGauges(std::vector<BundleKeyframe>& problem, const std::vector<BundleLandmark>& landmarks,
                GlobalBundleAdjustmentSummary& report) {
  DisjointSets<size_t> groups(problem.size());  // the keyframes the landmarks tie together
  std::vector<bool> tied(problem.size(), false);
  for (const BundleLandmark& landmark : landmarks) {
    for (const BundleObservation& o : landmark.observations) {
      groups.join(static_cast<size_t>(landmark.observations[0].keyframe), static_cast<size_t>(o.keyframe));
      tied[static_cast<size_t>(o.keyframe)] = true;
    }
  }
  report.keyframes = report.gauges = 0;
  for (size_t k = 0; k < problem.size(); ++k) {
    problem[k].fixed = tied[k] && groups.root(k) == k;
    report.keyframes += tied[k] ? 1 : 0;
    report.gauges += problem[k].fixed ? 1 : 0;
  }
}

}  // namespace

std::vector<RigidTransform> adjustWholeDive(const std::vector<GlobalKeyframe>& keyframes,
                                            const std::vector<LandmarkTrack>& tracks,
                                            const GlobalBundleAdjustmentOptions& options,
                                            GlobalBundleAdjustmentSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  for (const GlobalKeyframe& keyframe : keyframes) {
    if (!keyframe.features || !keyframe.rig) {
      throw std::invalid_argument("adjustWholeDive: every keyframe needs its features and its rig");
    }
  }
  GlobalBundleAdjustmentSummary report;
  std::vector<BundleLandmark> landmarks = problemLandmarks(keyframes, mergedTracks(tracks, keyframes.size()));
  std::vector<BundleKeyframe> problem;
  for (const GlobalKeyframe& keyframe : keyframes) problem.push_back({keyframe.world_from_camera, false, keyframe.rig});
  if (!landmarks.empty()) {
    holdGauges(problem, landmarks, report);
    const BundleAdjustmentSummary first = adjustBundle(problem, landmarks, *keyframes.front().rig, options.adjustment);
    report.rms_before_px = first.rms_before_px;
    report.observations_dropped = dropDisagreeing(landmarks, options.max_error_px);
    // Solved again from the poses the keyframes came with: a keyframe the
    // dropped sightings alone tied then keeps its own.
    for (size_t k = 0; k < problem.size(); ++k) problem[k].world_from_camera = keyframes[k].world_from_camera;
    holdGauges(problem, landmarks, report);
    const BundleAdjustmentSummary second = adjustBundle(problem, landmarks, *keyframes.front().rig, options.adjustment);
    report.landmarks = second.landmarks;
    report.observations = second.observations;
    report.rms_after_px = second.rms_after_px;
    report.converged = second.converged;
  }
  std::vector<RigidTransform> poses;
  for (const BundleKeyframe& keyframe : problem) poses.push_back(keyframe.world_from_camera);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (summary) *summary = report;
  return poses;
}

}  // namespace hullmap
