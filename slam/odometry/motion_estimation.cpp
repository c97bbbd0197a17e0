// SPDX-License-Identifier: GPL-3.0-or-later
#include "odometry/motion_estimation.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/features2d.hpp>
#include <random>

#include "geometry/rigid_alignment.h"
#include "geometry/rigid_update.h"
#include "odometry/patch_alignment.h"

namespace hullmap {
namespace {

using Pairs = std::vector<std::pair<int, int>>;

// Matches each way that agree: the earlier feature's best later partner
// has it as its own best, and is clearly better than the second best.
Pairs matchDescriptors(const cv::Mat& earlier, const cv::Mat& later, const MotionEstimationOptions& options) {
  Pairs pairs;
  if (earlier.empty() || later.empty()) return pairs;
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  std::vector<std::vector<cv::DMatch>> forward, backward;
  matcher.knnMatch(earlier, later, forward, 2);
  matcher.knnMatch(later, earlier, backward, 1);
  for (const std::vector<cv::DMatch>& candidates : forward) {
    if (candidates.empty()) continue;
    const cv::DMatch& best = candidates[0];
    if (best.distance > options.max_hamming) continue;
    if (candidates.size() > 1 && !(best.distance < options.ratio * candidates[1].distance)) continue;
    const std::vector<cv::DMatch>& back = backward[static_cast<size_t>(best.trainIdx)];
    if (back.empty() || back[0].trainIdx != best.queryIdx) continue;
    pairs.emplace_back(best.queryIdx, best.trainIdx);
  }
  return pairs;
}

// Where the earlier landmarks' left corners lie in the later image, by
// the motion the image's shift suggests: the rig moved without turning,
// towards the hull by what the zoom says (at the landmarks' median depth)
// and sideways so that the view's centre lands where the shift puts it;
// each landmark's point is then projected through the exact model. The
// zoom and shift themselves cannot follow the port's distortion across
// the view (points moved a third of it come out up to 60 px off); the
// model can. Nothing for a landmark that leaves the view.
std::vector<std::optional<Eigen::Vector2d>> predictedByShift(const StereoFeatures& earlier, const ImageShift& shift,
                                                             const StereoRig& rig) {
  std::vector<std::optional<Eigen::Vector2d>> predicted(earlier.size());
  if (earlier.size() == 0) return predicted;
  std::vector<double> depths;
  for (const Eigen::Vector3d& point : earlier.points) depths.push_back(point.z());
  std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
  const double depth = depths[depths.size() / 2];
  const std::optional<Ray> before = rig.left.backproject(shift.centre, Channel::kGreen);
  const std::optional<Ray> after = rig.left.backproject(shift(shift.centre), Channel::kGreen);
  std::optional<Eigen::Vector3d> seen_before, seen_after;
  if (before && after) {
    seen_before = before->pointAtZ(depth);
    seen_after = after->pointAtZ(depth / shift.zoom);
  }
  if (!seen_before || !seen_after) {
    for (size_t i = 0; i < earlier.size(); ++i) predicted[i] = shift(earlier.left_pixels[i]);
    return predicted;
  }
  const Eigen::Vector3d later_origin = *seen_before - *seen_after;  // in the earlier camera's frame
  for (size_t i = 0; i < earlier.size(); ++i) {
    predicted[i] = rig.left.project(earlier.points[i] - later_origin, Channel::kGreen);
  }
  return predicted;
}

// Matches near where each earlier landmark is predicted in the later left
// image: the best of the later landmarks within the radius, clearly
// better than the second, and no better partner of that later landmark.
Pairs matchNear(const StereoFeatures& earlier, const StereoFeatures& later,
                const std::vector<std::optional<Eigen::Vector2d>>& predicted_pixels,
                const MotionEstimationOptions& options) {
  const double radius = options.guided_radius_px;
  std::map<std::pair<int, int>, std::vector<int>> cells;
  auto cellOf = [radius](const Eigen::Vector2d& p) {
    return std::pair<int, int>{static_cast<int>(std::floor(p.x() / radius)), static_cast<int>(std::floor(p.y() / radius))};
  };
  for (size_t j = 0; j < later.size(); ++j) cells[cellOf(later.left_pixels[j])].push_back(static_cast<int>(j));
  std::map<int, std::pair<int, int>> best_of_later;  // later -> (distance, earlier)
  for (size_t i = 0; i < earlier.size(); ++i) {
    if (!predicted_pixels[i]) continue;
    const Eigen::Vector2d& predicted = *predicted_pixels[i];
    const auto [cx, cy] = cellOf(predicted);
    int best = -1, best_distance = 257, second_distance = 257;
    for (int y = cy - 1; y <= cy + 1; ++y) {
      for (int x = cx - 1; x <= cx + 1; ++x) {
        const auto found = cells.find({x, y});
        if (found == cells.end()) continue;
        for (int j : found->second) {
          if ((later.left_pixels[j] - predicted).norm() > radius) continue;
          const int distance = static_cast<int>(cv::norm(earlier.descriptors.row(static_cast<int>(i)),
                                                         later.descriptors.row(j), cv::NORM_HAMMING));
          if (distance < best_distance) {
            second_distance = best_distance;
            best_distance = distance;
            best = j;
          } else if (distance < second_distance) {
            second_distance = distance;
          }
        }
      }
    }
    if (best < 0 || best_distance > options.max_hamming) continue;
    if (second_distance <= 256 && !(best_distance < options.ratio * second_distance)) continue;
    const auto taken = best_of_later.find(best);
    if (taken == best_of_later.end() || best_distance < taken->second.first) {
      best_of_later[best] = {best_distance, static_cast<int>(i)};
    }
  }
  Pairs pairs;
  for (const auto& [later_index, entry] : best_of_later) pairs.emplace_back(entry.second, later_index);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

// Whether the earlier point and the later one moved by `motion` agree,
// within both points' covariances.
bool agree(const StereoFeatures& earlier, const StereoFeatures& later, const std::pair<int, int>& pair,
           const RigidTransform& motion, double chi2) {
  const Eigen::Matrix3d rotation = motion.rotation.toRotationMatrix();
  const Eigen::Vector3d difference = earlier.points[pair.first] - motion * later.points[pair.second];
  const Eigen::Matrix3d covariance =
      earlier.covariances[pair.first] + rotation * later.covariances[pair.second] * rotation.transpose();
  const Eigen::LDLT<Eigen::Matrix3d> solver(covariance);
  if (solver.info() != Eigen::Success) return false;
  return difference.dot(solver.solve(difference)) < chi2;
}

Pairs agreeing(const StereoFeatures& earlier, const StereoFeatures& later, const Pairs& pairs,
               const RigidTransform& motion, double chi2) {
  Pairs inliers;
  for (const auto& pair : pairs) {
    if (agree(earlier, later, pair, motion, chi2)) inliers.push_back(pair);
  }
  return inliers;
}

std::optional<RigidTransform> fitted(const StereoFeatures& earlier, const StereoFeatures& later, const Pairs& pairs) {
  std::vector<Eigen::Vector3d> from, to;
  for (const auto& [e, l] : pairs) {
    from.push_back(later.points[l]);
    to.push_back(earlier.points[e]);
  }
  return alignRigidly(from, to);
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// One landmark's point seen in one image: the residual (pixels) and its
// derivative by the motion's update (rotation, translation).
struct Observation {
  Eigen::Vector2d residual;
  Eigen::Matrix<double, 2, 6> jacobian;
};

// Where a pair's landmarks show in the other frame's images: each frame's
// windows about its landmark found again in the other frame's (left in
// left, right in right), starting where the motion puts the point.
struct CrossSightings {
  std::optional<Eigen::Vector2d> earlier_in_later[2], later_in_earlier[2];  // [left, right]
};

std::optional<Eigen::Vector2d> projected(const StereoRig& rig, int side, const Eigen::Vector3d& in_left) {
  const std::optional<ProjectionWithJacobian> projection =
      rig.camera(side).projectWithJacobian(rig.inCamera(side, in_left), Channel::kGreen, ImageBounds::kUnbounded);
  if (!projection) return std::nullopt;
  return projection->pixel;
}

CrossSightings crossSightings(const StereoFeatures& earlier, const StereoFeatures& later,
                              const std::pair<int, int>& pair, const RigidTransform& motion, const StereoRig& rig) {
  CrossSightings sightings;
  const Eigen::Vector3d earlier_in_later = motion.inverse() * earlier.points[pair.first];
  const Eigen::Vector3d later_in_earlier = motion * later.points[pair.second];
  for (int side = 0; side < 2; ++side) {
    const cv::Mat1f& earlier_image = side == 0 ? earlier.left_image : earlier.right_image;
    const cv::Mat1f& later_image = side == 0 ? later.left_image : later.right_image;
    const Eigen::Vector2d& earlier_pixel = side == 0 ? earlier.left_pixels[pair.first] : earlier.right_pixels[pair.first];
    const Eigen::Vector2d& later_pixel = side == 0 ? later.left_pixels[pair.second] : later.right_pixels[pair.second];
    if (const auto guess = projected(rig, side, earlier_in_later)) {
      sightings.earlier_in_later[side] = alignPatch(earlier_image, earlier_pixel, later_image, *guess);
    }
    if (const auto guess = projected(rig, side, later_in_earlier)) {
      sightings.later_in_earlier[side] = alignPatch(later_image, later_pixel, earlier_image, *guess);
    }
  }
  return sightings;
}

// The reprojection terms of one pair where its sightings were found: the
// earlier point in the later frame's images, the later point in the
// earlier frame's. `motion` maps later into earlier; updates are
// motion <- Exp(delta) motion.
std::vector<Observation> pairObservations(const StereoFeatures& earlier, const StereoFeatures& later,
                                          const std::pair<int, int>& pair, const CrossSightings& sightings,
                                          const RigidTransform& motion, const StereoRig& rig) {
  std::vector<Observation> observations;
  const Eigen::Matrix3d rotation = motion.rotation.toRotationMatrix();
  const Eigen::Matrix3d right_rotation = rig.right_from_left.rotation.toRotationMatrix();
  auto observe = [&](const Eigen::Vector3d& in_left, const Eigen::Matrix<double, 3, 6>& d_point,
                     const std::optional<Eigen::Vector2d>* seen) {
    for (int side = 0; side < 2; ++side) {
      if (!seen[side]) continue;
      const std::optional<ProjectionWithJacobian> projection = rig.camera(side).projectWithJacobian(
          rig.inCamera(side, in_left), Channel::kGreen, ImageBounds::kUnbounded);
      if (!projection) continue;
      const Eigen::Matrix<double, 3, 6> d_camera_point =
          side == 0 ? d_point : Eigen::Matrix<double, 3, 6>(right_rotation * d_point);
      observations.push_back({projection->pixel - *seen[side], projection->d_pixel_d_point * d_camera_point});
    }
  };
  // The earlier point in the later frame: X = motion^-1 P, so with
  // motion' = Exp(delta) motion, dX = R^T ([P]x omega - v).
  const Eigen::Vector3d p = earlier.points[pair.first];
  Eigen::Matrix<double, 3, 6> d_x;
  d_x << rotation.transpose() * skew(p), -rotation.transpose();
  observe(motion.inverse() * p, d_x, sightings.earlier_in_later);
  // The later point in the earlier frame: Y = motion Q, dY = -[Y]x omega + v.
  const Eigen::Vector3d y = motion * later.points[pair.second];
  Eigen::Matrix<double, 3, 6> d_y;
  d_y << -skew(y), Eigen::Matrix3d::Identity();
  observe(y, d_y, sightings.later_in_earlier);
  return observations;
}

// Gauss-Newton with Huber weights on the pairs' reprojection errors.
RigidTransform refined(const StereoFeatures& earlier, const StereoFeatures& later, const Pairs& pairs,
                       const std::vector<CrossSightings>& sightings, RigidTransform motion, const StereoRig& rig,
                       const MotionEstimationOptions& options) {
  for (int iteration = 0; iteration < options.refinement_iterations; ++iteration) {
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
    for (size_t k = 0; k < pairs.size(); ++k) {
      for (const Observation& o : pairObservations(earlier, later, pairs[k], sightings[k], motion, rig)) {
        const double norm = o.residual.norm();
        const double weight = norm <= options.huber_px ? 1.0 : options.huber_px / norm;
        normal += weight * o.jacobian.transpose() * o.jacobian;
        gradient += weight * o.jacobian.transpose() * o.residual;
      }
    }
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> solver(normal);
    if (solver.info() != Eigen::Success) break;
    const Eigen::Matrix<double, 6, 1> delta = -solver.solve(gradient);
    if (!delta.allFinite()) break;
    motion = updatedOnTheLeft(motion, delta.head<3>(), delta.tail<3>());
    if (delta.head<3>().norm() < 1e-8 && delta.tail<3>().norm() < 1e-8) break;
  }
  return motion;
}

}  // namespace

MotionEstimate estimateMotion(const StereoFeatures& earlier, const StereoFeatures& later, const StereoRig& rig,
                              const MotionEstimationOptions& options, std::uint64_t seed,
                              const std::optional<ImageShift>& image_shift) {
  MotionEstimate estimate;
  const Pairs pairs = image_shift ? matchNear(earlier, later, predictedByShift(earlier, *image_shift, rig), options)
                                  : matchDescriptors(earlier.descriptors, later.descriptors, options);
  estimate.matches = static_cast<int>(pairs.size());
  if (pairs.size() < 3 || static_cast<int>(pairs.size()) < options.min_inliers) return estimate;

  std::mt19937_64 random(seed);
  std::uniform_int_distribution<size_t> pick(0, pairs.size() - 1);
  Pairs best;
  int iterations = options.ransac_iterations;
  for (int iteration = 0; iteration < iterations; ++iteration) {
    const size_t a = pick(random), b = pick(random), c = pick(random);
    if (a == b || b == c || a == c) continue;
    const std::optional<RigidTransform> motion = fitted(earlier, later, {pairs[a], pairs[b], pairs[c]});
    if (!motion) continue;
    Pairs inliers = agreeing(earlier, later, pairs, *motion, options.inlier_chi2);
    if (inliers.size() <= best.size()) continue;
    best = std::move(inliers);
    // Enough samples to have drawn three inliers at least once, at this
    // inlier ratio, with the confidence asked for.
    const double all_inliers = std::pow(static_cast<double>(best.size()) / pairs.size(), 3);
    if (all_inliers >= 1) break;
    const double needed = std::log(1 - options.confidence) / std::log(1 - all_inliers);
    iterations = std::min(options.ransac_iterations, static_cast<int>(std::ceil(needed)));
  }
  if (static_cast<int>(best.size()) < options.min_inliers) return estimate;
  std::optional<RigidTransform> motion = fitted(earlier, later, best);
  if (!motion) return estimate;
  best = agreeing(earlier, later, pairs, *motion, options.inlier_chi2);
  if (static_cast<int>(best.size()) < options.min_inliers) return estimate;

  std::vector<CrossSightings> sightings;
  for (const auto& pair : best) sightings.push_back(crossSightings(earlier, later, pair, *motion, rig));
  const RigidTransform refined_motion = refined(earlier, later, best, sightings, *motion, rig, options);
  // The pairs seen in all four images, each within 3 px of where the
  // refined motion puts it.
  double squares = 0;
  int terms = 0;
  for (size_t k = 0; k < best.size(); ++k) {
    const std::vector<Observation> observations =
        pairObservations(earlier, later, best[k], sightings[k], refined_motion, rig);
    if (observations.size() != 4) continue;
    bool close = true;
    for (const Observation& o : observations) close = close && o.residual.norm() <= 3.0;
    if (!close) continue;
    estimate.inlier_pairs.push_back(best[k]);
    for (const Observation& o : observations) squares += o.residual.squaredNorm();
    terms += 4;
  }
  estimate.inliers = static_cast<int>(estimate.inlier_pairs.size());
  if (estimate.inliers < options.min_inliers) return estimate;
  estimate.found = true;
  estimate.earlier_from_later = refined_motion;
  estimate.rms_px = std::sqrt(squares / terms);
  return estimate;
}

}  // namespace hullmap
