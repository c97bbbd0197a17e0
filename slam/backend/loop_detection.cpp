// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/loop_detection.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <Eigen/QR>

namespace hullmap {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Where the view of a keyframe lies, and the path to it.
struct Placed {
  Eigen::Vector3d landmark_centroid;  // world
  Eigen::Vector3d axis;               // the optical axis, world
  double path_m = 0;                  // the camera's path from the first keyframe
};

std::vector<Placed> placed(const std::vector<LoopKeyframe>& keyframes, int last) {
  std::vector<Placed> places;
  for (int k = 0; k <= last; ++k) {
    const LoopKeyframe& keyframe = keyframes[static_cast<size_t>(k)];
    Placed place;
    place.landmark_centroid.setZero();
    for (const Eigen::Vector3d& point : keyframe.features->points) place.landmark_centroid += point;
    if (keyframe.features->size() > 0) place.landmark_centroid /= static_cast<double>(keyframe.features->size());
    place.landmark_centroid = keyframe.world_from_camera * place.landmark_centroid;
    place.axis = keyframe.world_from_camera.rotation * Eigen::Vector3d::UnitZ();
    if (k > 0) {
      place.path_m = places.back().path_m + (keyframe.world_from_camera.translation -
                                             keyframes[static_cast<size_t>(k - 1)].world_from_camera.translation)
                                                .norm();
    }
    places.push_back(place);
  }
  return places;
}

// The earlier keyframes `later` may see the same plates as, the nearest first.
std::vector<int> nearbyEarlier(const std::vector<Placed>& places, int later, const LoopDetectionOptions& options) {
  std::vector<std::pair<double, int>> near;
  const double cos_max = std::cos(options.max_view_angle_deg * kPi / 180);
  const Placed& b = places[static_cast<size_t>(later)];
  for (int earlier = 0; earlier + options.min_keyframe_gap <= later; ++earlier) {
    const Placed& a = places[static_cast<size_t>(earlier)];
    const double distance = (a.landmark_centroid - b.landmark_centroid).norm();
    if (distance > options.footprint_m + options.drift_share_of_path * (b.path_m - a.path_m)) continue;
    if (a.axis.dot(b.axis) < cos_max) continue;
    near.emplace_back(distance, earlier);
  }
  std::sort(near.begin(), near.end());
  std::vector<int> order;
  for (const auto& [distance, earlier] : near) order.push_back(earlier);
  return order;
}

// One earlier landmark followed into the later keyframe.
struct Followed {
  size_t landmark;                                  // index into the earlier features
  std::optional<Eigen::Vector2d> predicted[2];      // in the later images, by the present poses
  std::optional<Eigen::Vector2d> found[2];
};

// How the drift moved the predictions in the later left image: where a
// few large windows of the earlier one are found around their predicted
// pixels (many are not: the lights moved with the rig, so the shading
// across a large window changes; those found by chance lie anywhere), and
// the affine map from predicted to found pixels that most of them agree on
// within 2 px (a RANSAC over three at a time): a drifted shift moves all
// predictions alike, a drifted turn about the optical axis rotates them.
using PixelMap = Eigen::Matrix<double, 2, 3>;

std::optional<PixelMap> fittedMap(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                                  const std::vector<size_t>& chosen) {
  Eigen::MatrixXd design(chosen.size(), 3);
  Eigen::MatrixXd target(chosen.size(), 2);
  for (size_t r = 0; r < chosen.size(); ++r) {
    design.row(static_cast<Eigen::Index>(r)) << from[chosen[r]].x(), from[chosen[r]].y(), 1;
    target.row(static_cast<Eigen::Index>(r)) = to[chosen[r]].transpose();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  if (qr.rank() < 3) return std::nullopt;
  return PixelMap(qr.solve(target).transpose());
}

std::optional<PixelMap> driftCorrection(const StereoFeatures& earlier, const cv::Mat1f& earlier_left,
                                        const cv::Mat1f& later_left, const std::vector<Followed>& followed,
                                        const LoopDetectionOptions& options) {
  const int half = options.correction_window_px / 2, reach = options.correction_search_px;
  const size_t step = std::max<size_t>(1, followed.size() / static_cast<size_t>(options.correction_windows));
  const cv::Rect earlier_bounds(0, 0, earlier_left.cols, earlier_left.rows);
  const cv::Rect later_bounds(0, 0, later_left.cols, later_left.rows);
  std::vector<Eigen::Vector2d> predicted, found;
  for (size_t f = 0; f < followed.size(); f += step) {
    if (!followed[f].predicted[0]) continue;
    const Eigen::Vector2d& from = earlier.left_pixels[followed[f].landmark];
    const Eigen::Vector2d& to = *followed[f].predicted[0];
    const cv::Point window_at(static_cast<int>(std::lround(from.x())), static_cast<int>(std::lround(from.y())));
    const cv::Point area_at(static_cast<int>(std::lround(to.x())), static_cast<int>(std::lround(to.y())));
    const cv::Rect window(window_at.x - half, window_at.y - half, 2 * half + 1, 2 * half + 1);
    const cv::Rect area(area_at.x - half - reach, area_at.y - half - reach, 2 * (half + reach) + 1,
                        2 * (half + reach) + 1);
    if ((window & earlier_bounds) != window || (area & later_bounds) != area) continue;
    cv::Mat correlation;
    cv::matchTemplate(later_left(area), earlier_left(window), correlation, cv::TM_CCOEFF_NORMED);
    double best = 0;
    cv::Point at;
    cv::minMaxLoc(correlation, nullptr, &best, nullptr, &at);
    if (best < options.correction_min_correlation) continue;
    // The window's centre where it matched (to a pixel: the patch
    // alignment refines), for the corner's predicted pixel.
    predicted.push_back(to);
    found.emplace_back(area_at.x - reach + at.x + (from.x() - window_at.x),
                       area_at.y - reach + at.y + (from.y() - window_at.y));
  }
  if (predicted.size() < 3) return std::nullopt;
  std::mt19937_64 random(predicted.size());
  std::uniform_int_distribution<size_t> pick(0, predicted.size() - 1);
  auto agreeing = [&](const PixelMap& map) {
    std::vector<size_t> inliers;
    for (size_t i = 0; i < predicted.size(); ++i) {
      if ((map * predicted[i].homogeneous() - found[i]).norm() <= 2.0) inliers.push_back(i);
    }
    return inliers;
  };
  std::vector<size_t> best;
  for (int iteration = 0; iteration < 200; ++iteration) {
    const std::vector<size_t> sample{pick(random), pick(random), pick(random)};
    if (sample[0] == sample[1] || sample[1] == sample[2] || sample[0] == sample[2]) continue;
    const std::optional<PixelMap> map = fittedMap(predicted, found, sample);
    if (!map) continue;
    std::vector<size_t> inliers = agreeing(*map);
    if (inliers.size() > best.size()) best = std::move(inliers);
  }
  if (static_cast<int>(best.size()) < options.correction_min_agreeing ||
      best.size() < options.correction_min_agreeing_share * predicted.size()) {
    return std::nullopt;
  }
  return fittedMap(predicted, found, best);
}

// The earlier keyframe's landmarks in a problem of two keyframes, the
// earlier one fixed at the origin, the later one at `guess`: seen where
// they were found in the earlier images and in the later ones. `keep`
// picks the followed landmarks and the later sightings that count.
struct TwoViewProblem {
  std::vector<BundleKeyframe> keyframes;
  std::vector<BundleLandmark> landmarks;
};

TwoViewProblem twoViewProblem(const StereoFeatures& earlier, const std::vector<Followed>& followed,
                              const RigidTransform& guess) {
  TwoViewProblem problem;
  problem.keyframes = {{RigidTransform{}, true}, {guess, false}};
  for (const Followed& f : followed) {
    BundleLandmark landmark{earlier.points[f.landmark],
                            {{0, 0, earlier.left_pixels[f.landmark], std::nullopt}, {0, 1, earlier.right_pixels[f.landmark], std::nullopt}}};
    for (int side = 0; side < 2; ++side) {
      if (f.found[side]) landmark.observations.push_back({1, side, *f.found[side], std::nullopt});
    }
    problem.landmarks.push_back(std::move(landmark));
  }
  return problem;
}

// Whether keyframes `earlier` (a) and `later` (b) see the same plates, and
// how `b` lies from `a` if so.
std::optional<LoopClosure> verified(int earlier, const LoopKeyframe& a, const std::array<cv::Mat1f, 2>& a_images,
                                    int later, const LoopKeyframe& b, const std::array<cv::Mat1f, 2>& b_images,
                                    const RigidTransform& guess, const LoopDetectionOptions& options) {
  const StereoRig& rig = *b.rig;
  const RigidTransform b_from_a = guess.inverse();
  std::vector<Followed> followed;
  for (const size_t i : bestLandmarkPerCell(*a.features, options.cell_px)) {
    Followed f{i, {}, {}};
    const Eigen::Vector3d in_b = b_from_a * a.features->points[i];
    for (int side = 0; side < 2; ++side) f.predicted[side] = rig.camera(side).project(rig.inCamera(side, in_b), Channel::kGreen);
    if (f.predicted[0] || f.predicted[1]) followed.push_back(f);
  }
  const std::optional<PixelMap> correction =
      driftCorrection(*a.features, a_images[0], b_images[0], followed, options);
  if (!correction) return std::nullopt;
  std::vector<Followed> seen;
  for (Followed& f : followed) {
    for (int side = 0; side < 2; ++side) {
      if (!f.predicted[side]) continue;
      const Eigen::Vector2d& from = side == 0 ? a.features->left_pixels[f.landmark] : a.features->right_pixels[f.landmark];
      // The left image's correction serves the right one too: the rig
      // drifted as one.
      f.found[side] = alignPatch(a_images[side], from, b_images[side], *correction * f.predicted[side]->homogeneous(),
                                 options.alignment);
    }
    if (f.found[0] && f.found[1]) seen.push_back(f);
  }
  if (static_cast<int>(seen.size()) < options.min_landmarks) return std::nullopt;
  // Adjusted twice: with every sighting, then with those that agreed.
  auto agrees = [&options](const BundleObservation& o) { return agreesWithin(o, options.max_error_px); };
  auto allAgree = [&agrees](const BundleLandmark& landmark) {
    return std::all_of(landmark.observations.begin(), landmark.observations.end(), agrees);
  };
  TwoViewProblem problem = twoViewProblem(*a.features, seen, guess);
  adjustBundle(problem.keyframes, problem.landmarks, rig, options.adjustment);
  std::vector<Followed> agreeing;
  for (size_t j = 0; j < seen.size(); ++j) {
    if (allAgree(problem.landmarks[j])) agreeing.push_back(seen[j]);
  }
  if (static_cast<int>(agreeing.size()) < options.min_landmarks) return std::nullopt;
  problem = twoViewProblem(*a.features, agreeing, problem.keyframes[1].world_from_camera);
  const BundleAdjustmentSummary summary = adjustBundle(problem.keyframes, problem.landmarks, rig, options.adjustment);
  LoopClosure closure;
  closure.earlier = earlier;
  closure.later = later;
  closure.earlier_from_later = problem.keyframes[1].world_from_camera;
  closure.landmarks = static_cast<int>(agreeing.size());
  closure.rms_px = summary.rms_after_px;
  for (size_t j = 0; j < agreeing.size(); ++j) {
    if (!allAgree(problem.landmarks[j])) continue;
    LandmarkTrack track{earlier, agreeing[j].landmark, {}};
    for (const BundleObservation& o : problem.landmarks[j].observations) {
      if (o.keyframe == 1) track.sightings.push_back({later, o.side, o.pixel});
    }
    closure.tracks.push_back(std::move(track));
  }
  return closure;
}

}  // namespace

std::vector<LoopClosure> loopsOf(const std::vector<LoopKeyframe>& keyframes, int later, const KeyframeImages& images,
                                 const LoopDetectionOptions& options, LoopDetectionSummary& tally) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<LoopClosure> closures;
  const std::vector<Placed> places = placed(keyframes, later);
  const std::vector<int> candidates = nearbyEarlier(places, later, options);
  tally.candidates += static_cast<int>(candidates.size());
  const LoopKeyframe& b = keyframes[static_cast<size_t>(later)];
  std::array<cv::Mat1f, 2> b_images;
  for (size_t rank = 0; rank < candidates.size() && static_cast<int>(rank) < options.verified_per_keyframe; ++rank) {
    const int earlier = candidates[rank];
    const LoopKeyframe& a = keyframes[static_cast<size_t>(earlier)];
    if (b_images[0].empty()) b_images = images(later);
    ++tally.verified;
    const RigidTransform guess = a.world_from_camera.inverse() * b.world_from_camera;
    std::optional<LoopClosure> closure = verified(earlier, a, images(earlier), later, b, b_images, guess, options);
    if (!closure) continue;
    // A motion the odometry cannot have drifted from is a look-alike
    // plate, not the same one.
    const double path_between = places[static_cast<size_t>(later)].path_m - places[static_cast<size_t>(earlier)].path_m;
    const double allowed = options.footprint_m / 2 + options.drift_share_of_path * path_between;
    if ((guess.translation - closure->earlier_from_later.translation).norm() > allowed) continue;
    closures.push_back(std::move(*closure));
  }
  tally.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return closures;
}

}  // namespace hullmap
