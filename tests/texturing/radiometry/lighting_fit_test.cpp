// SPDX-License-Identifier: GPL-3.0-or-later
// The lighting fit of a painted plate seen by both cameras of the default
// rig from several standoffs and sideways offsets, each image formed
// exactly under a known lighting model: the fit must give that model back.
#include "radiometry/lighting_fit.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "rig/default_rig.h"
#include "support/lit_plate.h"
#include "support/painted_plate.h"

namespace hullmap {
namespace {

using testing_support::appendPlate;
using testing_support::litPlateImage;

constexpr double kPlateZ = 1.2;  // world z of the plate; the rig looks along +z from nearer
constexpr double kHalfWidth = 0.3;

// Attenuation of coastal water, blue green red; the left camera's beam
// narrower than the right's, a little differently per channel.
LightingModel trueLighting() {
  LightingModel model;
  model.attenuation_per_m = {0.3, 0.2, 0.35};
  for (int c = 0; c < 3; ++c) {
    model.flat_field[1][c] = {-1.2 - 0.05 * c, 0.3, 0};  // left
    model.flat_field[0][c] = {-0.9, 0.15 + 0.05 * c, 0};  // right
  }
  model.reference_distance_m = 0.7;
  return model;
}

struct Scene {
  TriangleMesh mesh;
  std::vector<FrameView> views;
  std::vector<std::vector<FaceView>> visible;
  std::vector<cv::Mat3b> images;
};

// The rig straight on to the plate from each of `rig_positions` (its
// left camera's offset from the plate's middle, and its distance).
Scene plateSeenFrom(const std::vector<Eigen::Vector3d>& rig_positions) {
  const auto start = std::chrono::steady_clock::now();
  Scene s;
  appendPlate(s.mesh, 24, kHalfWidth, kPlateZ);
  auto rig = std::make_shared<const StereoRig>(defaultRig());
  const auto left = std::shared_ptr<const RefractiveCamera>(rig, &rig->left);
  const auto right = std::shared_ptr<const RefractiveCamera>(rig, &rig->right);
  for (size_t k = 0; k < rig_positions.size(); ++k) {
    RigidTransform world_from_left;
    world_from_left.translation = Eigen::Vector3d(rig_positions[k].x(), rig_positions[k].y(), kPlateZ - rig_positions[k].z());
    const RigidTransform world_from_right = world_from_left * rig->right_from_left.inverse();
    s.views.push_back({k, true, left, world_from_left, world_from_left.inverse()});
    s.views.push_back({k, false, right, world_from_right, world_from_right.inverse()});
  }
  const MeshRayCaster caster(s.mesh);
  s.visible = visibleViews(s.mesh, caster, s.views);
  const LightingModel lighting = trueLighting();
  for (const FrameView& view : s.views) {
    s.images.push_back(litPlateImage(*view.camera, view.left, view.world_from_camera, kPlateZ, kHalfWidth, lighting));
  }
  std::printf("scene of %zu views in %.1f s\n", s.views.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return s;
}

// Three standoffs, each from the middle and from two sideways offsets: a
// face is seen from 0.45 to 1.1 m and, at each distance, both near the
// image's middle and towards its edge, so that distance and image
// position vary apart.
const Scene& plateScene() {
  static const Scene scene = plateSeenFrom({
      {-0.06, 0, 0.45},  {0.18, 0.12, 0.45},  {-0.3, -0.15, 0.45},  // 0.45 m from the plate
      {-0.06, 0, 0.7},   {0.25, -0.15, 0.7},  {-0.35, 0.2, 0.7},    // 0.7 m
      {-0.06, 0, 1.0},   {0.3, 0.25, 1.0},    {-0.4, -0.25, 1.0}});  // 1.0 m
  return scene;
}

// The largest error of the fit's coefficients from the truth's, and of its
// log flat field at rho = 0.25, 0.5, 0.75, 1 (what the coefficients are
// for; they are more alike in the middle of the image than at its edge).
struct FitErrors {
  double attenuation = 0, coefficient = 0, log_flat_field = 0;
};

FitErrors errorsOf(const LightingModel& fit, const LightingModel& truth) {
  FitErrors errors;
  for (int c = 0; c < 3; ++c) {
    errors.attenuation = std::max(errors.attenuation, std::abs(fit.attenuation_per_m[c] - truth.attenuation_per_m[c]));
    for (int camera = 0; camera < 2; ++camera) {
      const auto &a = fit.flat_field[camera][c], &b = truth.flat_field[camera][c];
      for (int k = 0; k < 3; ++k) errors.coefficient = std::max(errors.coefficient, std::abs(a[k] - b[k]));
      for (const double rho : {0.25, 0.5, 0.75, 1.0}) {
        const double r2 = rho * rho;
        const double difference = (a[0] - b[0]) * r2 + (a[1] - b[1]) * r2 * r2 + (a[2] - b[2]) * r2 * r2 * r2;
        errors.log_flat_field = std::max(errors.log_flat_field, std::abs(difference));
      }
    }
  }
  return errors;
}

void print(const char* what, const LightingFit& fit, const FitErrors& errors) {
  std::printf("%s: %ld observations, %ld outliers, %zu faces; residual rms %.4f %.4f %.4f\n", what, fit.observations,
              fit.outliers, fit.faces, fit.residual_rms[0], fit.residual_rms[1], fit.residual_rms[2]);
  std::printf("  attenuation %.4f %.4f %.4f per m, reference %.3f m\n", fit.model.attenuation_per_m[0],
              fit.model.attenuation_per_m[1], fit.model.attenuation_per_m[2], fit.model.reference_distance_m);
  for (int camera = 1; camera >= 0; --camera) {
    for (int c = 0; c < 3; ++c) {
      const auto& a = fit.model.flat_field[camera][c];
      std::printf("  %s %d: a %.4f %.4f %.4f\n", camera ? "left" : "right", c, a[0], a[1], a[2]);
    }
  }
  std::printf("  largest errors: attenuation %.4f per m, coefficient %.4f, log flat field %.4f\n", errors.attenuation,
              errors.coefficient, errors.log_flat_field);
  std::printf("  beta's standard error %.4f %.4f %.4f per m, independent distance spread %.4f m\n",
              fit.attenuation_standard_error_per_m[0], fit.attenuation_standard_error_per_m[1],
              fit.attenuation_standard_error_per_m[2], fit.independent_distance_spread_m[1]);
}

TEST(LightingFit, RecoversTheAttenuationAndFlatFieldsAnImageSetWasLitWith) {
  const Scene& scene = plateScene();
  const LightingFit fit =
      fitLighting(scene.mesh, scene.views, scene.visible, [&](size_t v) { return scene.images[v]; });
  const LightingModel truth = trueLighting();
  const FitErrors errors = errorsOf(fit.model, truth);
  print("clean", fit, errors);

  EXPECT_EQ(fit.faces, scene.mesh.faces.size());  // every face is seen by several views
  // Some 13 views a face, 3 channels each (measured: 43440 kept, 1602 left
  // out: the residuals, of the 8-bit rounding, are so small that three
  // robust deviations are a few tenths of a per cent of brightness).
  EXPECT_GT(fit.observations, 35000);
  EXPECT_LT(fit.outliers, fit.observations / 10);
  for (const double rms : fit.residual_rms) EXPECT_LT(rms, 0.005);  // measured 0.0025 to 0.0027
  // The median of the distances the faces were seen from, 0.45 to 1.1 m
  // (measured 0.794 m).
  EXPECT_GT(fit.model.reference_distance_m, 0.65);
  EXPECT_LT(fit.model.reference_distance_m, 0.9);
  // Measured: 0.0004 per m; 0.0097; 0.0119.
  EXPECT_LT(errors.attenuation, 0.003);
  EXPECT_LT(errors.coefficient, 0.03);
  EXPECT_LT(errors.log_flat_field, 0.025);
  // Seen from 0.45 to 1.1 m, beta is told from the flat field.
  for (int c = 0; c < 3; ++c) {
    EXPECT_TRUE(fit.attenuation_identified[c]);
    EXPECT_LT(fit.attenuation_standard_error_per_m[c], 0.005);  // measured 0.0001
  }
}

// The largest change of the log flat fields at rho = 0.25 .. 1 between two fits.
double logFlatFieldMove(const LightingModel& a, const LightingModel& b) { return errorsOf(a, b).log_flat_field; }

TEST(LightingFit, AFishInOneViewLeavesTheFitWhereItWas) {
  const Scene& scene = plateScene();
  const LightingFit clean =
      fitLighting(scene.mesh, scene.views, scene.visible, [&](size_t v) { return scene.images[v]; });
  // A dark fish, a third as bright as the plate behind it, across part of
  // the plate in the left image of the nearest middle view.
  const auto in_fish = [](const Eigen::Vector2d& pixel) {
    const double du = (pixel.x() - 400) / 150, dv = (pixel.y() - 300) / 80;
    return du * du + dv * dv;  // <= 1 inside
  };
  std::vector<cv::Mat3b> images = scene.images;
  cv::Mat3b fish = images[0].clone();
  for (int v = 0; v < fish.rows; ++v) {
    for (int u = 0; u < fish.cols; ++u) {
      if (in_fish(Eigen::Vector2d(u, v)) > 1) continue;
      for (int c = 0; c < 3; ++c) fish(v, u)[c] = static_cast<uchar>(std::max(12, fish(v, u)[c] / 3));
    }
  }
  images[0] = fish;
  // The faces whose centroid lies well under the fish.
  std::vector<bool> under_fish(scene.mesh.faces.size(), false);
  long fish_faces = 0;
  for (size_t f = 0; f < scene.mesh.faces.size(); ++f) {
    const auto& [a, b, c] = scene.mesh.faces[f];
    const Eigen::Vector3d centroid =
        (scene.mesh.positions[a] + scene.mesh.positions[b] + scene.mesh.positions[c]).cast<double>() / 3;
    const std::optional<Eigen::Vector2d> pixel =
        scene.views[0].camera->project(scene.views[0].camera_from_world * centroid, Channel::kGreen);
    under_fish[f] = pixel && in_fish(*pixel) < 0.8;
    fish_faces += under_fish[f];
  }
  ASSERT_GT(fish_faces, 30);
  const LightingFit fit = fitLighting(scene.mesh, scene.views, scene.visible, [&](size_t v) { return images[v]; });
  const LightingModel truth = trueLighting();
  const FitErrors errors = errorsOf(fit.model, truth);
  print("with a fish", fit, errors);
  std::printf("  %ld faces under the fish; %ld outliers more than without; log flat field moved %.4f\n", fish_faces,
              fit.outliers - clean.outliers, logFlatFieldMove(fit.model, clean.model));

  // The fish's view of each face under it disagrees with the face's other
  // views, and those others agree (each face's median, not its mean, is
  // what its views are held to): measured 122 more outliers, 50 faces.
  long fish_views = 0, other_views = 0;
  for (const auto& [face, view] : fit.disagreeing) {
    if (!under_fish[face]) continue;
    fish_views += view == 0;
    other_views += view != 0;
  }
  EXPECT_GE(fish_views, fish_faces * 9 / 10);
  EXPECT_LT(other_views, fish_faces / 5);
  EXPECT_GE(fit.outliers - clean.outliers, 2 * fish_faces);
  EXPECT_LE(fit.outliers - clean.outliers, 6 * fish_faces);
  for (const double rms : fit.residual_rms) EXPECT_LT(rms, 0.015);  // measured 0.0042 to 0.0046
  // Measured: 0.0004 per m; 0.0195; 0.0127, and moved 0.0032 from the
  // clean fit.
  EXPECT_LT(errors.attenuation, 0.003);
  EXPECT_LT(errors.coefficient, 0.08);
  EXPECT_LT(errors.log_flat_field, 0.035);
  EXPECT_LT(logFlatFieldMove(fit.model, clean.model), 0.02);
}

// Seen from one standoff only, a face's distance in a view follows from
// where it lies in the image, and the fit says that beta is not identified.
TEST(LightingFit, SaysWhenOneStandoffLeavesTheAttenuationUnidentified) {
  const Scene scene = plateSeenFrom({{-0.06, 0, 0.7}, {0.25, -0.15, 0.7}, {-0.35, 0.2, 0.7}, {0.3, 0.25, 0.7}});
  const LightingFit one_standoff =
      fitLighting(scene.mesh, scene.views, scene.visible, [&](size_t v) { return scene.images[v]; });
  const LightingFit three_standoffs =
      fitLighting(plateScene().mesh, plateScene().views, plateScene().visible,
                  [&](size_t v) { return plateScene().images[v]; });
  print("one standoff", one_standoff, errorsOf(one_standoff.model, trueLighting()));
  for (int c = 0; c < 3; ++c) {
    EXPECT_FALSE(one_standoff.attenuation_identified[c]);
    // Measured 0.0033 m against 0.23 m.
    EXPECT_LT(one_standoff.independent_distance_spread_m[c], 0.1 * three_standoffs.independent_distance_spread_m[c]);
  }
}

}  // namespace
}  // namespace hullmap
