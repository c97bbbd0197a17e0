// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <deque>
#include <utility>
#include <vector>

#include "backend/landmark_track.h"
#include "backend/local_bundle_adjustment.h"
#include "features/stereo_features.h"
#include "odometry/patch_alignment.h"

namespace hullmap {

// The sliding window of the latest keyframes that the local bundle
// adjustment works on (as ORB-SLAM's local mapping does, Mur-Artal et al.
// 2015, here on stereo keyframes and the refractive model).
//
// Each keyframe brings landmarks: its stereo features, at most one per
// cell of the image so that the window is held by the whole view. A
// landmark is seen in its own keyframe where its corner and its stereo
// partner lie, and in every other keyframe of the window where its 13 x
// 13 px windows of its own keyframe's images are found again (patch
// alignment, from where the present poses project it): corners detected
// anew in another keyframe are the same point only to a pixel or so,
// windows found again to a few hundredths. So a landmark that stays in
// view ties three, four or five keyframes together, not only the two a
// frame-to-frame motion joins. The oldest keyframe of the window is held
// fixed (the gauge); sightings more than `max_error_px` off after the
// adjustment are dropped. A keyframe leaving the window keeps its
// landmarks' sightings (and the others' sightings in it) for the global
// bundle adjustment after the loop closure (tracks()).
struct KeyframeWindowOptions {
  // On the demo dive 3, 4, 5 and 8 keyframes gave ATEs of 2.9 to 3.1 mm
  // (3.9 mm without the adjustment); 3 costs least.
  int keyframes = 3;
  int cell_px = 48;  // one landmark per cell followed
  double max_error_px = 3.0;
  PatchAlignmentOptions alignment;
  BundleAdjustmentOptions adjustment;
};

class KeyframeWindow {
 public:
  explicit KeyframeWindow(const KeyframeWindowOptions& options = {}) : options_(options) {}

  // Adds the latest keyframe (`features` with their images), looks for the
  // window's landmarks in its images and for its landmarks in the
  // window's, drops the oldest keyframe beyond the window, and adjusts.
  BundleAdjustmentSummary add(int id, const RigidTransform& world_from_camera, const StereoFeatures& features,
                              const StereoRig& rig);
  // Lets every keyframe go (tracking started a new segment: nothing ties
  // it to the last one).
  void clear();
  // Every landmark seen in more than its own keyframe so far, with its
  // sightings as the adjustments last agreed with them: those of the
  // keyframes gone from the window and of those still in it.
  std::vector<LandmarkTrack> tracks() const;
  // The window's keyframes (their ids) and their poses, adjusted.
  std::vector<std::pair<int, RigidTransform>> poses() const;

 private:
  struct Landmark {
    size_t feature;            // index into its keyframe's stereo features
    Eigen::Vector2d pixel[2];  // in its own keyframe's left and right image
    Eigen::Vector3d world;
    std::vector<KeyframeSighting> elsewhere;  // in other keyframes (`keyframe`: their ids)
  };
  struct Entry {
    int id;
    RigidTransform world_from_camera;
    cv::Mat1f image[2];  // left, right (as their windows are compared: matchingChannel)
    std::vector<Landmark> landmarks;
  };
  // Where `landmark`'s windows of `from`'s images lie in `to`'s, from where
  // the present poses put its point: a sighting per image found.
  void sight(const Landmark& landmark, const Entry& from, const Entry& to, const StereoRig& rig,
             std::vector<KeyframeSighting>& sightings) const;
  void lookForOthers(Entry& latest, const StereoRig& rig);
  BundleAdjustmentSummary adjust(const StereoRig& rig);
  // The tracks of a keyframe leaving the window.
  void keepTracksOf(const Entry& leaving);

  KeyframeWindowOptions options_;
  std::deque<Entry> window_;
  std::vector<LandmarkTrack> kept_tracks_;
};

}  // namespace hullmap
