// SPDX-License-Identifier: GPL-3.0-or-later
// Multi-view fusion through the exact refractive model: frames that see one
// tilted plane, behind a tilted port, agree on points that lie on it; a
// frame whose depths are off does not join them.
#include "fusion/multi_view_fusion.h"

#include <gtest/gtest.h>

#include <memory>

#include "support/rig_variants.h"

namespace hullmap {
namespace {

// The plane n . x = d in the world (the first frame's camera frame).
const Eigen::Vector3d kPlaneNormal = Eigen::Vector3d(0.3, 0.2, -1).normalized();
const double kPlaneDistance = kPlaneNormal.dot(Eigen::Vector3d(0, 0, 0.6));

double planeDistance(const Eigen::Vector3f& point) {
  return std::abs(kPlaneNormal.dot(point.cast<double>()) - kPlaneDistance);
}

class PlaneFrames : public ::testing::Test {
 protected:
  void SetUp() override {
    camera_ = std::make_shared<RefractiveCamera>(
        testing_support::withTiltedPort(defaultRig().left, 3, 40, 0.008));
    rays_ = std::make_shared<PixelRays>(*camera_, Channel::kGreen);
    for (int k = 0; k < 3; ++k) frames_.push_back(frameAt(Eigen::Vector3d(0.02 * k, 0.01 * k, 0)));
  }

  // A frame translated by `offset`, with every pixel's true depth to the plane.
  FusionFrame frameAt(const Eigen::Vector3d& offset) const {
    FusionFrame frame;
    frame.world_from_camera.translation = offset;
    frame.camera_from_world = frame.world_from_camera.inverse();
    frame.camera = camera_;
    frame.rays = rays_;
    const ImageSize& size = camera_->imageSize();
    frame.depth = cv::Mat1f::zeros(size.height, size.width);
    frame.confidence = cv::Mat1f(size.height, size.width, 0.8f);
    frame.colour = cv::Mat3b(size.height, size.width, cv::Vec3b(10, 100, 200));
    for (int v = 0; v < size.height; ++v) {
      for (int u = 0; u < size.width; ++u) {
        const std::optional<Ray> ray = camera_->backproject(Eigen::Vector2d(u, v), Channel::kGreen);
        if (!ray) continue;
        const Eigen::Vector3d origin = ray->origin + offset;
        const double along = (kPlaneDistance - kPlaneNormal.dot(origin)) / kPlaneNormal.dot(ray->direction);
        frame.depth(v, u) = static_cast<float>((ray->origin + along * ray->direction).z());
      }
    }
    smoothDepthForNormals(frame, 32);
    return frame;
  }

  std::vector<MergedObservation> fuse(const FusionOptions& options, FusionCounts& counts) const {
    std::vector<const FusionFrame*> frames;
    std::vector<Eigen::AlignedBox3f> footprints;
    std::vector<cv::Mat1b> used;
    for (const FusionFrame& frame : frames_) {
      frames.push_back(&frame);
      Eigen::AlignedBox3f box = worldFootprint(frame, 8);
      box.min().array() -= 0.01f;
      box.max().array() += 0.01f;
      footprints.push_back(box);
      used.emplace_back(frame.depth.size(), 0);
    }
    const Eigen::AlignedBox3f everywhere(Eigen::Vector3f::Constant(-10), Eigen::Vector3f::Constant(10));
    return fuseRegion(frames, footprints, used, everywhere, options, counts);
  }

  std::shared_ptr<RefractiveCamera> camera_;
  std::shared_ptr<PixelRays> rays_;
  std::vector<FusionFrame> frames_;
};

TEST_F(PlaneFrames, FramesOfOnePlaneAgreeOnPointsThatLieOnIt) {
  FusionOptions options;
  options.min_views = 3;
  FusionCounts counts;
  const std::vector<MergedObservation> points = fuse(options, counts);
  // Most of a frame's pixels see the other two frames' share of the plane.
  ASSERT_GT(points.size(), 300000u);
  double worst = 0;
  size_t true_normals = 0;
  for (const MergedObservation& point : points) {
    worst = std::max(worst, planeDistance(point.position));
    ASSERT_EQ(point.views, 3);
    true_normals += point.depth_normal.cast<double>().dot(kPlaneNormal) > 0.999 ? 1 : 0;
  }
  // Within the normal radius of the image's border the depth maps give no
  // normal; there the merged one faces the cameras instead.
  EXPECT_GT(true_normals, points.size() * 95 / 100);
  // Each observation is its own pixel's exact point on the plane; their
  // weighted mean lies on it too, but for float rounding.
  EXPECT_LT(worst, 1e-5);
  const MergedObservation& any = points[points.size() / 2];
  EXPECT_NEAR(any.rgb[0], 200, 1e-3);  // red, sampled where red's own projection lands
  EXPECT_NEAR(any.rgb[1], 100, 1e-3);
  EXPECT_NEAR(any.rgb[2], 10, 1e-3);
  EXPECT_NEAR(any.confidence, 0.8f, 1e-6);
  EXPECT_EQ(counts.depth_differs, 0);
}

TEST_F(PlaneFrames, AFrameWhoseDepthsAreOffDoesNotAgree) {
  frames_[2].depth *= 1.03f;  // 3 % too far: beyond the 1 % the others allow
  smoothDepthForNormals(frames_[2], 32);
  FusionOptions options;
  options.min_views = 3;
  FusionCounts counts;
  EXPECT_TRUE(fuse(options, counts).empty());
  EXPECT_GT(counts.depth_differs, 0);
  options.min_views = 2;
  const std::vector<MergedObservation> points = fuse(options, counts);
  ASSERT_GT(points.size(), 100000u);
  for (const MergedObservation& point : points) {
    ASSERT_EQ(point.views, 2);
    ASSERT_LT(planeDistance(point.position), 1e-5);  // the two frames that agree, not the third
  }
}

}  // namespace
}  // namespace hullmap
