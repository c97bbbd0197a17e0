// SPDX-License-Identifier: GPL-3.0-or-later
#include "backend/ekf_slam.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "odometry/image_shift.h"

namespace hullmap {
namespace {

// Where the blocks of the state sit in its covariance.
constexpr int kPosition = 0, kRotation = 3, kVelocity = 6, kAngularVelocity = 9, kMotionSize = 12;
int pointIndex(size_t landmark) { return kMotionSize + 3 * static_cast<int>(landmark); }

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Quaterniond exponential(const Eigen::Vector3d& rotation) {
  const double angle = rotation.norm();
  return angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation / angle)) : Eigen::Quaterniond::Identity();
}

Eigen::Vector3d logarithm(const Eigen::Quaterniond& rotation) {
  const Eigen::AngleAxisd angle_axis(rotation.normalized());
  return angle_axis.angle() * angle_axis.axis();
}

// A landmark's predicted pixels in both images and their Jacobians in the
// pose (p, theta) and in its point; nothing where it leaves either image.
struct Prediction {
  Eigen::Vector4d pixels;  // left x, y, right x, y
  Eigen::Matrix<double, 4, 6> d_pose;
  Eigen::Matrix<double, 4, 3> d_point;
};

std::optional<Prediction> predictPixels(const Eigen::Vector3d& world, const Eigen::Vector3d& position,
                                        const Eigen::Matrix3d& world_from_camera, const StereoRig& rig) {
  const Eigen::Vector3d in_left = world_from_camera.transpose() * (world - position);
  Prediction prediction;
  for (int side = 0; side < 2; ++side) {
    const std::optional<ProjectionWithJacobian> projection =
        rig.camera(side).projectWithJacobian(rig.inCamera(side, in_left), Channel::kGreen, ImageBounds::kInside);
    if (!projection) return std::nullopt;
    const Eigen::Matrix3d to_side =
        side == 0 ? Eigen::Matrix3d::Identity() : rig.right_from_left.rotation.toRotationMatrix();
    const Eigen::Matrix<double, 2, 3> d_left = projection->d_pixel_d_point * to_side;
    prediction.pixels.segment<2>(2 * side) = projection->pixel;
    // in_left = R^T (Y - p): d/dp = -R^T, d/dY = R^T, and with R Exp(theta)
    // in place of R, in_left + [in_left]x theta to first order.
    prediction.d_pose.block<2, 3>(2 * side, kPosition) = -d_left * world_from_camera.transpose();
    prediction.d_pose.block<2, 3>(2 * side, kRotation) = d_left * skew(in_left);
    prediction.d_point.middleRows<2>(2 * side) = d_left * world_from_camera.transpose();
  }
  return prediction;
}

// Where the window of `patch` about `at` shows best in `image` within
// `radius` of `centre` (zero-mean normalised cross-correlation at whole
// pixels, the window's own fraction of a pixel carried over); nothing
// where the best is not clearly better than any other more than 2 px
// from it (a repeating pattern, bare paint) or the area leaves the image.
std::optional<Eigen::Vector2d> searchWindow(const cv::Mat1f& patch, const Eigen::Vector2d& at, const cv::Mat1f& image,
                                            const Eigen::Vector2d& centre, double radius, int window_radius,
                                            double margin) {
  const int r = window_radius, reach = static_cast<int>(std::ceil(radius));
  const cv::Point anchor(static_cast<int>(std::lround(at.x())), static_cast<int>(std::lround(at.y())));
  const cv::Rect window(anchor.x - r, anchor.y - r, 2 * r + 1, 2 * r + 1);
  const cv::Point middle(static_cast<int>(std::lround(centre.x())), static_cast<int>(std::lround(centre.y())));
  const cv::Rect area(middle.x - reach - r, middle.y - reach - r, 2 * (reach + r) + 1, 2 * (reach + r) + 1);
  if ((window & cv::Rect(0, 0, patch.cols, patch.rows)) != window ||
      (area & cv::Rect(0, 0, image.cols, image.rows)) != area) {
    return std::nullopt;
  }
  cv::Mat1f correlation;
  cv::matchTemplate(image(area), patch(window), correlation, cv::TM_CCOEFF_NORMED);
  double best = 0;
  cv::Point at_best;
  cv::minMaxLoc(correlation, nullptr, &best, nullptr, &at_best);
  const cv::Rect near(at_best.x - 2, at_best.y - 2, 5, 5);
  cv::Mat1b elsewhere(correlation.size(), 255);
  elsewhere(near & cv::Rect(0, 0, correlation.cols, correlation.rows)).setTo(0);
  double second = -1;
  cv::minMaxLoc(correlation, nullptr, &second, nullptr, nullptr, elsewhere);
  if (best - second < margin) return std::nullopt;
  return Eigen::Vector2d(area.x + at_best.x + r, area.y + at_best.y + r) + (at - Eigen::Vector2d(anchor.x, anchor.y));
}

}  // namespace

struct EkfSlam::Association {
  std::vector<Measurement> measurements;
  std::vector<bool> in_view, measured;  // per landmark
  int landmarks_in_view = 0;
};

EkfSlam::EkfSlam(const EkfSlamOptions& options, const RigidTransform& world_from_first)
    : options_(options), world_from_first_(world_from_first) {}

std::vector<EkfSlam::MapPoint> EkfSlam::map() const {
  std::vector<MapPoint> points = retired_;
  for (size_t j = 0; j < landmarks_.size(); ++j) points.push_back({points_[j], landmarks_[j].frame});
  return points;
}

void EkfSlam::start(const StereoFeatures& features, int frame) {
  while (!landmarks_.empty()) removeLandmark(landmarks_.size() - 1);
  covariance_ = Eigen::MatrixXd::Zero(kMotionSize, kMotionSize);
  // The pose starts the segment's frame (exact); the velocities are
  // unknown until the odometry places the next frame.
  covariance_.block<3, 3>(kVelocity, kVelocity) = Eigen::Matrix3d::Identity();
  covariance_.block<3, 3>(kAngularVelocity, kAngularVelocity) = Eigen::Matrix3d::Identity();
  velocity_.setZero();
  angular_velocity_.setZero();
  velocity_known_ = false;
  expandMap(features, {}, frame);
}

void EkfSlam::transformMotionCovariance(const Eigen::Matrix<double, 12, 12>& transition) {
  // P = F P F^T with F the identity outside the motion block: its rows,
  // then its columns.
  const Eigen::MatrixXd rows = transition * covariance_.topRows<kMotionSize>();
  covariance_.topRows<kMotionSize>() = rows;
  const Eigen::MatrixXd columns = covariance_.leftCols<kMotionSize>() * transition.transpose();
  covariance_.leftCols<kMotionSize>() = columns;
}

void EkfSlam::predict(double dt) {
  const Eigen::Quaterniond turn = exponential(angular_velocity_ * dt);
  position_ += velocity_ * dt;
  orientation_ = (orientation_ * turn).normalized();
  // The transition's Jacobian on the motion block; the landmarks stay.
  // d theta' / d w is the right Jacobian of the turn times dt, the
  // identity to first order in the turn (a few hundredths of a radian
  // between frames).
  Eigen::Matrix<double, 12, 12> transition = Eigen::Matrix<double, 12, 12>::Identity();
  transition.block<3, 3>(kPosition, kVelocity) = dt * Eigen::Matrix3d::Identity();
  transition.block<3, 3>(kRotation, kRotation) = turn.toRotationMatrix().transpose();
  transition.block<3, 3>(kRotation, kAngularVelocity) = dt * Eigen::Matrix3d::Identity();
  transformMotionCovariance(transition);
  // White-noise accelerations integrated over the interval (Bar-Shalom et
  // al. 2001, the continuous white noise acceleration model): per axis,
  // q [dt^3/3, dt^2/2; dt^2/2, dt] over (position, velocity).
  auto addNoise = [&](int pose_block, int rate_block, double sigma) {
    const double q = sigma * sigma;
    const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
    covariance_.block<3, 3>(pose_block, pose_block) += q * dt * dt * dt / 3 * identity;
    covariance_.block<3, 3>(pose_block, rate_block) += q * dt * dt / 2 * identity;
    covariance_.block<3, 3>(rate_block, pose_block) += q * dt * dt / 2 * identity;
    covariance_.block<3, 3>(rate_block, rate_block) += q * dt * identity;
  };
  addNoise(kPosition, kVelocity, options_.acceleration_sigma);
  addNoise(kRotation, kAngularVelocity, options_.angular_acceleration_sigma);
}

std::optional<RigidTransform> EkfSlam::odometryMotion(const StereoFeatures& features, const StereoRig& rig) const {
  if (!previous_) return std::nullopt;
  const std::uint64_t seed = static_cast<std::uint64_t>(frame_) * 0x9E3779B97F4A7C15ull;
  MotionEstimate estimate = estimateMotion(*previous_, features, rig, options_.motion, seed);
  if (!estimate.found) {
    const std::optional<ImageShift> shift = imageShift(previous_->left_image, features.left_image);
    if (shift) estimate = estimateMotion(*previous_, features, rig, options_.motion, seed + 1, shift);
  }
  if (!estimate.found) return std::nullopt;
  return estimate.earlier_from_later;
}

void EkfSlam::transitionByOdometry(const RigidTransform& motion, double dt) {
  // pose' = pose * motion: p' = p + R t, R' = R M, so dp'/dp = I,
  // dp'/dtheta = -R [t]x, dtheta'/dtheta = M^T; the motion's own noise
  // enters as R (translation) and the identity (rotation). The velocities
  // are the motion's over the interval, known to its noise and no longer
  // tied to anything else in the state.
  const Eigen::Matrix3d rotation = orientation_.toRotationMatrix();
  Eigen::Matrix<double, 12, 12> transition = Eigen::Matrix<double, 12, 12>::Zero();
  transition.block<3, 3>(kPosition, kPosition).setIdentity();
  transition.block<3, 3>(kPosition, kRotation) = -rotation * skew(motion.translation);
  transition.block<3, 3>(kRotation, kRotation) = motion.rotation.toRotationMatrix().transpose();
  transformMotionCovariance(transition);
  const double translation_variance = options_.odometry_translation_sigma_m * options_.odometry_translation_sigma_m;
  const double rotation_variance = options_.odometry_rotation_sigma_rad * options_.odometry_rotation_sigma_rad;
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  covariance_.block<3, 3>(kPosition, kPosition) += translation_variance * identity;  // R (s^2 I) R^T
  covariance_.block<3, 3>(kRotation, kRotation) += rotation_variance * identity;
  covariance_.block<3, 3>(kVelocity, kVelocity) = translation_variance / (dt * dt) * identity;
  covariance_.block<3, 3>(kAngularVelocity, kAngularVelocity) = rotation_variance / (dt * dt) * identity;
  const Eigen::Vector3d before = position_;
  position_ += rotation * motion.translation;
  orientation_ = (orientation_ * motion.rotation).normalized();
  velocity_ = (position_ - before) / dt;
  angular_velocity_ = logarithm(motion.rotation) / dt;
}

EkfSlam::Association EkfSlam::associate(const StereoFeatures& features, const StereoRig& rig,
                                        const std::vector<bool>& measured_before) const {
  Association association;
  const size_t count = landmarks_.size();
  association.measured.assign(count, false);
  std::vector<char> in_view(count, 0);  // not vector<bool>: written from several threads
  // The frame's corners by cell, for the search regions.
  const double cell = std::max(8.0, options_.max_search_radius_px / 2);
  std::map<std::pair<int, int>, std::vector<size_t>> corners_of_cell;
  for (size_t i = 0; i < features.size(); ++i) {
    const Eigen::Vector2d& pixel = features.left_pixels[i];
    corners_of_cell[{static_cast<int>(pixel.x() / cell), static_cast<int>(pixel.y() / cell)}].push_back(i);
  }
  const Eigen::Matrix3d rotation = orientation_.toRotationMatrix();
  const double variance = options_.measurement_sigma_px * options_.measurement_sigma_px;
  std::vector<std::optional<Measurement>> found(count);
#pragma omp parallel for schedule(dynamic, 8)
  for (size_t j = 0; j < count; ++j) {
    const std::optional<Prediction> prediction = predictPixels(points_[j], position_, rotation, rig);
    if (!prediction) continue;
    in_view[j] = 1;
    if (!measured_before.empty() && measured_before[j]) continue;
    const int at = pointIndex(j);
    const Eigen::Matrix<double, 4, 6>& h_pose = prediction->d_pose;
    const Eigen::Matrix<double, 4, 3>& h_point = prediction->d_point;
    const Eigen::Matrix4d innovation =
        h_pose * covariance_.topLeftCorner<6, 6>() * h_pose.transpose() +
        h_pose * covariance_.block<6, 3>(0, at) * h_point.transpose() +
        h_point * covariance_.block<3, 6>(at, 0) * h_pose.transpose() +
        h_point * covariance_.block<3, 3>(at, at) * h_point.transpose() + variance * Eigen::Matrix4d::Identity();
    const Eigen::Matrix2d left_innovation = innovation.topLeftCorner<2, 2>();
    const Eigen::Matrix2d left_information = left_innovation.inverse();
    const Eigen::Vector2d predicted_left = prediction->pixels.head<2>();
    const double spread = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(left_innovation).eigenvalues()(1));
    const double radius = std::min(options_.max_search_radius_px, std::sqrt(options_.corner_gate_chi2) * spread);
    // Where the gate is small, the landmark's window is correlated over all
    // of it (MonoSLAM's active search: no corner needs to be found again);
    // where it is wide, the corner with the nearest descriptor inside it
    // is the guess.
    Eigen::Vector2d guess[2];
    const Landmark& landmark = landmarks_[j];
    if (radius <= options_.max_window_search_px) {
      const std::optional<Eigen::Vector2d> left =
          searchWindow(landmark.patch[0], landmark.at[0], features.left_image, predicted_left, radius,
                       options_.alignment.radius_px, options_.window_margin);
      if (!left) continue;
      // The right pixel given the left one: its conditional innovation.
      const Eigen::Matrix2d right_given_left = innovation.bottomRightCorner<2, 2>() -
                                               innovation.bottomLeftCorner<2, 2>() * left_information *
                                                   innovation.topRightCorner<2, 2>();
      const Eigen::Vector2d right_centre = prediction->pixels.tail<2>() + innovation.bottomLeftCorner<2, 2>() *
                                                                               left_information *
                                                                               (*left - predicted_left);
      const double right_spread =
          std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(right_given_left).eigenvalues()(1));
      const double right_radius = std::max(2.0, std::sqrt(options_.corner_gate_chi2) * right_spread);
      const std::optional<Eigen::Vector2d> right =
          searchWindow(landmark.patch[1], landmark.at[1], features.right_image, right_centre, right_radius,
                       options_.alignment.radius_px, options_.window_margin);
      if (!right) continue;
      guess[0] = *left;
      guess[1] = *right;
    } else {
      int best_distance = options_.max_hamming + 1;
      std::optional<size_t> best;
      const int x0 = static_cast<int>((predicted_left.x() - radius) / cell);
      const int x1 = static_cast<int>((predicted_left.x() + radius) / cell);
      const int y0 = static_cast<int>((predicted_left.y() - radius) / cell);
      const int y1 = static_cast<int>((predicted_left.y() + radius) / cell);
      for (int cy = y0; cy <= y1; ++cy) {
        for (int cx = x0; cx <= x1; ++cx) {
          const auto corners = corners_of_cell.find({cx, cy});
          if (corners == corners_of_cell.end()) continue;
          for (const size_t i : corners->second) {
            const Eigen::Vector2d offset = features.left_pixels[i] - predicted_left;
            if (offset.norm() > radius || offset.dot(left_information * offset) > options_.corner_gate_chi2) continue;
            const int distance = static_cast<int>(
                cv::norm(landmark.descriptor, features.descriptors.row(static_cast<int>(i)), cv::NORM_HAMMING));
            if (distance < best_distance) {
              best_distance = distance;
              best = i;
            }
          }
        }
      }
      if (!best) continue;
      guess[0] = features.left_pixels[*best];
      guess[1] = features.right_pixels[*best];
    }
    Measurement measurement{j, {}};
    bool aligned = true;
    const cv::Mat1f* image[2] = {&features.left_image, &features.right_image};
    for (int side = 0; side < 2 && aligned; ++side) {
      const std::optional<Eigen::Vector2d> pixel =
          alignPatch(landmark.patch[side], landmark.at[side], *image[side], guess[side], options_.alignment);
      if (pixel) measurement.pixel[side] = *pixel;
      aligned = pixel.has_value();
    }
    if (!aligned) continue;
    Eigen::Vector4d residual;
    residual << measurement.pixel[0] - predicted_left, measurement.pixel[1] - prediction->pixels.tail<2>();
    if (residual.dot(innovation.ldlt().solve(residual)) > options_.measurement_gate_chi2) continue;
    found[j] = measurement;
  }
  association.in_view.assign(in_view.begin(), in_view.end());
  std::vector<Measurement> gated;
  for (size_t j = 0; j < count; ++j) {
    association.landmarks_in_view += in_view[j];
    if (found[j]) gated.push_back(*found[j]);
  }
  // A handful of pairings cannot outvote a wrong one.
  if (gated.size() >= 4) association.measurements = consistentMeasurements(gated, rig);
  for (const Measurement& measurement : association.measurements) association.measured[measurement.landmark] = true;
  return association;
}

std::vector<EkfSlam::Measurement> EkfSlam::consistentMeasurements(const std::vector<Measurement>& measurements,
                                                                  const StereoRig& rig) const {
  // The pose alone fitted to every measurement, the landmarks' points held
  // where the state has them (Gauss-Newton from the prediction, Huber
  // weights at 1 px): a wrong pairing is far from that fit, however wide
  // the gates were.
  Eigen::Vector3d position = position_;
  Eigen::Matrix3d rotation = orientation_.toRotationMatrix();
  const double huber_px = 1.0;
  for (int iteration = 0; iteration < 8; ++iteration) {
    Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero();
    for (const Measurement& measurement : measurements) {
      const std::optional<Prediction> prediction = predictPixels(points_[measurement.landmark], position, rotation, rig);
      if (!prediction) continue;
      for (int side = 0; side < 2; ++side) {
        const Eigen::Vector2d residual = measurement.pixel[side] - prediction->pixels.segment<2>(2 * side);
        const double norm = residual.norm();
        const double weight = norm <= huber_px ? 1.0 : huber_px / norm;
        const Eigen::Matrix<double, 2, 6> jacobian = prediction->d_pose.middleRows<2>(2 * side);
        normal += weight * jacobian.transpose() * jacobian;
        gradient += weight * jacobian.transpose() * residual;
      }
    }
    const Eigen::Matrix<double, 6, 1> step = normal.ldlt().solve(gradient);
    if (!step.allFinite()) break;
    position += step.head<3>();
    rotation = rotation * exponential(step.tail<3>()).toRotationMatrix();
    if (step.norm() < 1e-9) break;
  }
  std::vector<Measurement> consistent;
  for (const Measurement& measurement : measurements) {
    const std::optional<Prediction> prediction = predictPixels(points_[measurement.landmark], position, rotation, rig);
    if (prediction && (measurement.pixel[0] - prediction->pixels.head<2>()).norm() <= options_.max_fit_error_px &&
        (measurement.pixel[1] - prediction->pixels.tail<2>()).norm() <= options_.max_fit_error_px) {
      consistent.push_back(measurement);
    }
  }
  return consistent;
}

void EkfSlam::update(const std::vector<Measurement>& measurements, const StereoRig& rig) {
  const int n = static_cast<int>(covariance_.rows());
  const int m = 4 * static_cast<int>(measurements.size());
  const Eigen::Matrix3d rotation = orientation_.toRotationMatrix();
  // H is sparse: each landmark's rows touch the pose and its own point, so
  // P H^T and H P H^T are built block by block.
  Eigen::MatrixXd covariance_h(n, m);  // P H^T
  Eigen::VectorXd innovation(m);
  std::vector<Prediction> predictions;
  for (size_t i = 0; i < measurements.size(); ++i) {
    const Measurement& measurement = measurements[i];
    const std::optional<Prediction> prediction = predictPixels(points_[measurement.landmark], position_, rotation, rig);
    predictions.push_back(*prediction);  // associate() projected it from this state
    const int at = pointIndex(measurement.landmark);
    covariance_h.middleCols<4>(4 * static_cast<int>(i)) =
        covariance_.leftCols<6>() * prediction->d_pose.transpose() +
        covariance_.middleCols<3>(at) * prediction->d_point.transpose();
    innovation.segment<2>(4 * static_cast<int>(i)) = measurement.pixel[0] - prediction->pixels.head<2>();
    innovation.segment<2>(4 * static_cast<int>(i) + 2) = measurement.pixel[1] - prediction->pixels.tail<2>();
  }
  Eigen::MatrixXd innovation_covariance(m, m);
  for (size_t i = 0; i < measurements.size(); ++i) {
    const int at = pointIndex(measurements[i].landmark);
    innovation_covariance.middleRows<4>(4 * static_cast<int>(i)) =
        predictions[i].d_pose * covariance_h.topRows<6>() + predictions[i].d_point * covariance_h.middleRows<3>(at);
  }
  innovation_covariance.diagonal().array() += options_.measurement_sigma_px * options_.measurement_sigma_px;
  const Eigen::LLT<Eigen::MatrixXd> factor(innovation_covariance);
  // K = P H^T S^-1, as (S^-1 (P H^T)^T)^T.
  const Eigen::MatrixXd gain = factor.solve(covariance_h.transpose()).transpose();
  const Eigen::VectorXd correction = gain * innovation;
  covariance_.noalias() -= gain * covariance_h.transpose();
  covariance_ = (0.5 * (covariance_ + covariance_.transpose())).eval();
  position_ += correction.segment<3>(kPosition);
  orientation_ = (orientation_ * exponential(correction.segment<3>(kRotation))).normalized();
  velocity_ += correction.segment<3>(kVelocity);
  angular_velocity_ += correction.segment<3>(kAngularVelocity);
  for (size_t j = 0; j < points_.size(); ++j) points_[j] += correction.segment<3>(pointIndex(j));
}

double EkfSlam::residualRmsPx(const std::vector<Measurement>& measurements, const StereoRig& rig) const {
  const Eigen::Matrix3d rotation = orientation_.toRotationMatrix();
  double squares = 0;
  int counted = 0;
  for (const Measurement& measurement : measurements) {
    const std::optional<Prediction> prediction = predictPixels(points_[measurement.landmark], position_, rotation, rig);
    if (!prediction) continue;
    squares += (measurement.pixel[0] - prediction->pixels.head<2>()).squaredNorm() +
               (measurement.pixel[1] - prediction->pixels.tail<2>()).squaredNorm();
    counted += 2;
  }
  return counted > 0 ? std::sqrt(squares / counted) : 0;
}

void EkfSlam::removeLandmark(size_t index) {
  retired_.push_back({points_[index], landmarks_[index].frame});
  // The last landmark takes the removed one's place, in the state and in
  // the covariance, so that nothing else moves.
  const size_t last = landmarks_.size() - 1;
  const int from = pointIndex(last), to = pointIndex(index);
  if (index != last) {
    points_[index] = points_[last];
    landmarks_[index] = std::move(landmarks_[last]);
    covariance_.middleRows<3>(to) = covariance_.middleRows<3>(from);
    covariance_.middleCols<3>(to) = covariance_.middleCols<3>(from);
  }
  points_.pop_back();
  landmarks_.pop_back();
  covariance_.conservativeResize(from, from);
}

void EkfSlam::prune(const std::vector<bool>& measured, const std::vector<bool>& in_view, bool count_misses) {
  for (size_t j = landmarks_.size(); j-- > 0;) {
    if (!in_view[j]) {
      removeLandmark(j);
    } else if (measured[j]) {
      landmarks_[j].misses = 0;
    } else if (count_misses && ++landmarks_[j].misses > options_.max_misses) {
      removeLandmark(j);
    }
  }
}

void EkfSlam::expandMap(const StereoFeatures& features, const std::vector<Measurement>& measured, int frame) {
  const int cell_px = options_.cell_px;
  auto cellOf = [cell_px](const Eigen::Vector2d& pixel) {
    return std::pair<int, int>{static_cast<int>(pixel.x() / cell_px), static_cast<int>(pixel.y() / cell_px)};
  };
  std::map<std::pair<int, int>, bool> taken;
  for (const Measurement& measurement : measured) taken[cellOf(measurement.pixel[0])] = true;
  std::vector<size_t> candidates = bestLandmarkPerCell(features, cell_px);
  // The best known first, while there is room.
  std::sort(candidates.begin(), candidates.end(), [&features](size_t a, size_t b) {
    return features.covariances[a].trace() < features.covariances[b].trace();
  });
  const Eigen::Matrix3d rotation = orientation_.toRotationMatrix();
  const int margin = options_.alignment.radius_px + 3;
  for (const size_t i : candidates) {
    if (static_cast<int>(landmarks_.size()) >= options_.max_landmarks) break;
    if (taken[cellOf(features.left_pixels[i])]) continue;
    // The surroundings of its windows, kept to find them again later.
    Landmark landmark{frame, {}, {}, features.descriptors.row(static_cast<int>(i)).clone(), 0};
    const cv::Mat1f* image[2] = {&features.left_image, &features.right_image};
    const Eigen::Vector2d pixel[2] = {features.left_pixels[i], features.right_pixels[i]};
    bool inside = true;
    for (int side = 0; side < 2; ++side) {
      const int x = static_cast<int>(std::floor(pixel[side].x())) - margin;
      const int y = static_cast<int>(std::floor(pixel[side].y())) - margin;
      const cv::Rect box(x, y, 2 * margin + 2, 2 * margin + 2);
      inside = inside && (box & cv::Rect(0, 0, image[side]->cols, image[side]->rows)) == box;
      if (!inside) break;
      landmark.patch[side] = (*image[side])(box).clone();
      landmark.at[side] = pixel[side] - Eigen::Vector2d(x, y);
    }
    if (!inside) continue;
    taken[cellOf(pixel[0])] = true;
    // The inverse observation: Y = p + R X, so dY/dp = I, dY/dtheta = -R [X]x, dY/dX = R.
    const Eigen::Vector3d& in_camera = features.points[i];
    Eigen::Matrix<double, 3, 6> d_pose;
    d_pose << Eigen::Matrix3d::Identity(), -rotation * skew(in_camera);
    const int n = static_cast<int>(covariance_.rows());
    const Eigen::MatrixXd cross = d_pose * covariance_.topRows<6>();  // 3 x n
    const Eigen::Matrix3d own = cross.leftCols<6>() * d_pose.transpose() +
                                rotation * features.covariances[i] * rotation.transpose();
    covariance_.conservativeResize(n + 3, n + 3);
    covariance_.bottomLeftCorner(3, n) = cross;
    covariance_.topRightCorner(n, 3) = cross.transpose();
    covariance_.bottomRightCorner<3, 3>() = own;
    points_.push_back(position_ + rotation * in_camera);
    landmarks_.push_back(std::move(landmark));
  }
}

EkfSlamFrame EkfSlam::track(StereoFeatures features, const StereoRig& rig, double timestamp_s) {
  const int frame = frame_++;
  EkfSlamFrame result;
  TrackedFrame& tracked = result.tracked;
  tracked.landmarks = static_cast<int>(features.size());
  if (poses_.empty()) {
    position_ = world_from_first_.translation;
    orientation_ = world_from_first_.rotation.normalized();
    start(features, frame);
    tracked.world_from_camera = world_from_first_;
    tracked.keyframe = true;
    poses_.push_back(world_from_first_);
    last_timestamp_s_ = timestamp_s;
    previous_ = std::move(features);
    result.state_landmarks = static_cast<int>(landmarks_.size());
    return result;
  }
  // A timestamp that does not advance (a duplicated one) is taken as the
  // last interval: the images moved on all the same.
  const double elapsed = timestamp_s - last_timestamp_s_;
  const double dt = elapsed > 0 ? elapsed : (last_interval_s_ > 0 ? last_interval_s_ : 1.0 / 30);
  if (elapsed > 0) last_interval_s_ = elapsed;
  last_timestamp_s_ = timestamp_s;
  // The transition: constant velocity where the velocity is known, the
  // odometry's motion where it is not or where the constant velocity's
  // prediction finds too few landmarks (then from the state before it).
  const MotionState before{position_, orientation_, velocity_, angular_velocity_, covariance_};
  std::optional<RigidTransform> motion;
  if (!velocity_known_) motion = odometryMotion(features, rig);
  if (motion) {
    transitionByOdometry(*motion, dt);
    result.placed_by_odometry = true;
  } else {
    predict(dt);
  }
  Association association = associate(features, rig);
  const int wanted = std::max(options_.min_measurements, association.landmarks_in_view / 4);
  // (Where the velocity was unknown the odometry was tried already.)
  if (static_cast<int>(association.measurements.size()) < wanted && velocity_known_ &&
      (motion = odometryMotion(features, rig))) {
    position_ = before.position;
    orientation_ = before.orientation;
    velocity_ = before.velocity;
    angular_velocity_ = before.angular_velocity;
    covariance_ = before.covariance;
    transitionByOdometry(*motion, dt);
    result.placed_by_odometry = true;
    association = associate(features, rig);
  }
  tracked.matches = association.landmarks_in_view;
  tracked.inliers = static_cast<int>(association.measurements.size());
  // Measured by enough landmarks, or by the odometry's motion (a jump to
  // the next transect leaves few landmarks in view; those few that agree
  // are fused all the same).
  const bool measured = tracked.inliers >= options_.min_measurements || result.placed_by_odometry;
  if (measured && tracked.inliers >= 4) {
    update(association.measurements, rig);
    // With the pose now known to a fraction of a pixel, the landmarks in
    // view that were not measured are looked for again from their sharper
    // predictions, and fused as a second update.
    const Association again = associate(features, rig, association.measured);
    if (!again.measurements.empty()) {
      update(again.measurements, rig);
      for (const Measurement& measurement : again.measurements) {
        association.measured[measurement.landmark] = true;
        association.measurements.push_back(measurement);
      }
      tracked.inliers = static_cast<int>(association.measurements.size());
    }
    tracked.rms_px = residualRmsPx(association.measurements, rig);
  }
  if (measured) {
    tracked.status = lost_in_a_row_ > 0 ? TrackingStatus::kRelocalised : TrackingStatus::kTracked;
    lost_in_a_row_ = 0;
    velocity_known_ = true;
  } else {
    tracked.status = TrackingStatus::kLost;
    ++lost_in_a_row_;
  }
  prune(association.measured, association.in_view, measured);
  const RigidTransform pose{orientation_, position_};
  if (measured) {
    const size_t landmarks_before = landmarks_.size();
    expandMap(features, association.measurements, frame);
    tracked.keyframe = landmarks_.size() > landmarks_before;
    previous_ = std::move(features);
  } else if (lost_in_a_row_ >= options_.frames_lost_before_new_segment &&
             static_cast<int>(features.size()) >= options_.min_measurements) {
    // Nothing ties this frame to the ones before: a new segment from the
    // predicted pose, with the landmarks of this frame.
    ++segment_;
    lost_in_a_row_ = 0;
    start(features, frame);
    tracked.keyframe = true;
    previous_ = std::move(features);
  } else {
    previous_.reset();  // a predicted pose is nothing to measure the next frame from
  }
  tracked.world_from_camera = pose;
  tracked.segment = segment_;
  poses_.push_back(pose);
  result.state_landmarks = static_cast<int>(landmarks_.size());
  return result;
}

}  // namespace hullmap
