// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "features/stereo_features.h"
#include "odometry/motion_estimation.h"
#include "odometry/patch_alignment.h"
#include "odometry/visual_odometry.h"

namespace hullmap {

// EKF-SLAM with the refractive observation model (the thesis' chapter 12;
// the filter itself after Davison et al. 2007, MonoSLAM, here on stereo
// landmarks): one extended Kalman filter over the rig's pose, its velocity
// and the world points of the landmarks in view, with their full joint
// covariance.
//
// - State: the left camera's position p and orientation R in the world
//   (R kept as a quaternion, its uncertainty as a small rotation on the
//   right, R Exp(theta)), the linear velocity v (world) and the angular
//   velocity w (camera frame), then 3 coordinates per landmark.
// - Transition: constant velocity, p += v dt, R = R Exp(w dt), driven by
//   white-noise linear and angular accelerations.
// - Observation: a landmark's pixel in the left and in the right image,
//   through the exact refractive projection of each camera (its analytic
//   Jacobian chained with the rigid motion's).
// - Inverse observation (map expansion): a new landmark's world point from
//   its stereo triangulation and the present pose, with its covariance and
//   its cross-covariance with the whole state.
// - Data association, gated: each landmark's predicted pixel and
//   innovation covariance bound where it may lie in the new frame
//   (chi-square, 2 degrees of freedom). A small gate is searched whole for
//   the landmark's 13 x 13 px window of the frame it was found in (active
//   search, MonoSLAM's), then the right image within the right pixel's
//   gate given the left; in a wide gate the ORB corner with the nearest
//   descriptor is the guess. Either way the windows are then found again
//   to a hundredth of a pixel (patch alignment: a corner found again is
//   the same point only to a pixel or so), and the pair of pixels is kept
//   only within the 4-degree chi-square gate of the innovation and near a
//   robust fit of the pose to all of the frame's pairs.
//
// Where the prediction is no guide (the first frames, or a sharp turn at
// the end of a transect) the transition is the frame's motion from the
// last one by the stereo visual odometry (odometry-driven EKF-SLAM, the
// odometry's motion as the control input with its own noise), and the
// association is tried again. The odometry sees the same corners as the
// observations, so the two are not quite independent; it is used only
// where the constant velocity fails. A frame measured neither by enough
// landmarks nor by the odometry is lost: its pose is the prediction,
// flagged; after a few in a row the filter starts a new segment from the
// predicted pose, as the keyframe back end does.
//
// Landmarks leave the state when their point leaves either image or they
// go unmeasured a few frames: the map the filter carries is the one in
// view, so its cost per frame stays bounded (the update costs the cube of
// the landmarks in view, not of the dive's).
struct EkfSlamOptions {
  // In the state at once. On the demo dive 60, 100, 150, 200 and 300 gave
  // ATEs of 8.6, 8.5, 3.9, 2.9 and 2.5 mm at about the same speed (the
  // features dominate); 200 is about what a frame's cells bring.
  int max_landmarks = 200;
  // New landmarks fill the cells of the left image (this size) that hold
  // no landmark measured in the frame.
  int cell_px = 64;
  double measurement_sigma_px = 0.25;    // a landmark's window found again, each pixel coordinate
  double acceleration_sigma = 0.05;       // m/s^2 per sqrt(Hz): the white noise driving v
  double angular_acceleration_sigma = 0.05;  // rad/s^2 per sqrt(Hz): the white noise driving w
  // The odometry's motion, where it drives the transition: its noise.
  double odometry_translation_sigma_m = 0.001;
  double odometry_rotation_sigma_rad = 0.001;
  // Squared Mahalanobis distances: the corner's search region (2 degrees
  // of freedom) and the measured pair of pixels (4), both at 99.9 %.
  double corner_gate_chi2 = 13.82;
  double measurement_gate_chi2 = 18.47;
  double max_search_radius_px = 64;  // however uncertain the prediction
  // A gate of at most this radius is searched whole for the landmark's
  // window; a wider one for its corner. The best window must beat any
  // other more than 2 px away by window_margin (correlation).
  double max_window_search_px = 32;
  double window_margin = 0.05;
  // Gated pairings further than this (either image) from the pose fitted
  // to all of a frame's (a robust fit of the pose alone) are dropped
  // before the update: with a wide gate a wrong corner can pass it.
  double max_fit_error_px = 2.0;
  int max_hamming = 64;
  int min_measurements = 12;  // in a frame, to call it tracked
  int max_misses = 2;         // frames in a row a landmark in view may go unmeasured
  int frames_lost_before_new_segment = 3;
  // Windows found again several frames later on the hull's faint paint
  // correlate less than 0.8 (the keyframe window's threshold) about a
  // third of the time (on the demo dive's first frames).
  PatchAlignmentOptions alignment = {6, 12, 3.0, 0.6};
  MotionEstimationOptions motion;  // the odometry that places the pose where the prediction cannot
};

struct EkfSlamFrame {
  TrackedFrame tracked;   // inliers: landmarks measured; matches: landmarks predicted in view
  bool placed_by_odometry = false;
  int state_landmarks = 0;  // in the state after the frame
};

class EkfSlam {
 public:
  explicit EkfSlam(const EkfSlamOptions& options = {}, const RigidTransform& world_from_first = RigidTransform{});

  // The next frame, taken at `timestamp_s`; `rig` with that frame's water.
  EkfSlamFrame track(StereoFeatures features, const StereoRig& rig, double timestamp_s);

  // Every frame's pose as the filter had it right after that frame.
  const std::vector<RigidTransform>& framePoses() const { return poses_; }

  // Every landmark the filter held, its point as last estimated (the
  // sparse map), with the frame it was first seen in.
  struct MapPoint {
    Eigen::Vector3d world;
    int frame;
  };
  std::vector<MapPoint> map() const;

  // The present state's covariance (for tests): the 12 x 12 block of the
  // pose (p, theta) and velocities (v, w), in that order.
  Eigen::Matrix<double, 12, 12> motionCovariance() const { return covariance_.topLeftCorner<12, 12>(); }

 private:
  struct Landmark {
    int frame;  // first seen
    // Its windows' surroundings in the frame it was found in (matching
    // channel), and where in them its two pixels lie.
    cv::Mat1f patch[2];
    Eigen::Vector2d at[2];
    cv::Mat descriptor;
    int misses = 0;
  };
  struct Measurement {
    size_t landmark;
    Eigen::Vector2d pixel[2];
  };
  struct Association;
  struct MotionState {
    Eigen::Vector3d position;
    Eigen::Quaterniond orientation;
    Eigen::Vector3d velocity, angular_velocity;
    Eigen::MatrixXd covariance;
  };

  void start(const StereoFeatures& features, int frame);
  // The covariance through a transition that changes only the motion
  // block (pose and velocities) by its Jacobian `transition`.
  void transformMotionCovariance(const Eigen::Matrix<double, 12, 12>& transition);
  void predict(double dt);
  // The motion from the last frame measured by the stereo visual
  // odometry (RANSAC on the landmarks' points, refined on the refractive
  // reprojection error), and the transition that takes it in place of
  // the constant velocity.
  std::optional<RigidTransform> odometryMotion(const StereoFeatures& features, const StereoRig& rig) const;
  void transitionByOdometry(const RigidTransform& motion, double dt);
  // The landmarks measured in the frame; those marked in `measured_before`
  // are passed over.
  Association associate(const StereoFeatures& features, const StereoRig& rig,
                        const std::vector<bool>& measured_before = {}) const;
  // The measurements that agree with one pose: those within
  // max_fit_error_px of the pose fitted to them all.
  std::vector<Measurement> consistentMeasurements(const std::vector<Measurement>& measurements,
                                                  const StereoRig& rig) const;
  void update(const std::vector<Measurement>& measurements, const StereoRig& rig);
  double residualRmsPx(const std::vector<Measurement>& measurements, const StereoRig& rig) const;
  void prune(const std::vector<bool>& measured, const std::vector<bool>& in_view, bool count_misses);
  void removeLandmark(size_t index);
  void expandMap(const StereoFeatures& features, const std::vector<Measurement>& measured, int frame);

  EkfSlamOptions options_;
  RigidTransform world_from_first_;
  // The state: pose, velocities and the landmarks' points (world), with
  // the joint covariance over (p, theta, v, w, landmark 0, landmark 1, ...).
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero(), angular_velocity_ = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> points_;
  std::vector<Landmark> landmarks_;
  Eigen::MatrixXd covariance_;
  bool velocity_known_ = false;

  std::vector<MapPoint> retired_;
  std::vector<RigidTransform> poses_;
  std::optional<StereoFeatures> previous_;  // the last frame measured, for the odometry
  double last_timestamp_s_ = 0, last_interval_s_ = 0;
  int frame_ = 0, segment_ = 0, lost_in_a_row_ = 0;
};

}  // namespace hullmap
