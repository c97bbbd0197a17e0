// SPDX-License-Identifier: GPL-3.0-or-later
//
// `hullmap bench stereo`: hullmap's refractive stereo beside the two
// baselines users reach for today, on a simulated dive's frames against
// its ground truth, in one run:
// (a) OpenCV's StereoSGBM on grey images rectified with the perspective
//     approximation (a pinhole with k1 k2 p1 p2 k3) fitted under water;
// (b) OpenCV's StereoSGBM on hullmap's pseudo-rectified images, taking the
//     epipolar curves for rows (its depth from hullmap's exact model);
// (c) hullmap: semi-global matching along the curves.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "calibration/opencv_conversion.h"
#include "camera/perspective_approximation.h"
#include "bench_stereo.h"
#include "commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/robust_statistics.h"
#include "dataset/dive.h"
#include "dataset/image_file.h"
#include "dense_stereo/refractive_stereo.h"
#include "depth_errors.h"
#include "stereo_options.h"

namespace hullmap::cli {
namespace {

namespace fs = std::filesystem;
using Side = PseudoRectification::Side;

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Grey as users make it of colour images (OpenCV's luminance weights).
cv::Mat greyOf(const cv::Mat& image) {
  cv::Mat grey = image;
  if (image.channels() >= 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return eightBitChannel(grey, 0);
}

// OpenCV's StereoSGBM as its documentation suggests it for one channel:
// 5 x 5 blocks, P1 = 8 x 25, P2 = 32 x 25, the three-way mode; its levels
// a multiple of 16, as it requires.
cv::Ptr<cv::StereoSGBM> openCvMatcher(int min_disparity, int disparities) {
  return cv::StereoSGBM::create(min_disparity, (disparities + 15) / 16 * 16, 5, 8 * 25, 32 * 25, 1, 0, 10, 100, 2,
                                cv::StereoSGBM::MODE_SGBM_3WAY);
}

// Baseline (a): the perspective approximation's rectification, its maps
// and the way back from raw left pixels.
struct PerspectiveRectification {
  cv::Mat left_x, left_y, right_x, right_y;
  cv::Mat q;               // disparity -> rectified 3D
  cv::Matx33d left_from_rectified;
  cv::Mat raw_to_rectified;  // CV_32FC2: each raw left pixel in the rectified image
  int min_disparity = 0;

  PerspectiveRectification(const StereoRig& rig, double fit_distance_m, double max_depth_m, const ImageSize& size) {
    const Lens left = PerspectiveApproximation::fit(rig.left, fit_distance_m).lens(Channel::kGreen);
    const Lens right = PerspectiveApproximation::fit(rig.right, fit_distance_m).lens(Channel::kGreen);
    const cv::Mat k1 = cameraMatrix(left.intrinsics()), d1 = distortionVector(left.distortion());
    const cv::Mat k2 = cameraMatrix(right.intrinsics()), d2 = distortionVector(right.distortion());
    const Eigen::Matrix3d r = rig.right_from_left.rotation.toRotationMatrix();
    const cv::Mat rotation = (cv::Mat_<double>(3, 3) << r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0),
                              r(2, 1), r(2, 2));
    const Eigen::Vector3d& t = rig.right_from_left.translation;
    const cv::Mat translation = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
    cv::Mat r1, r2, p1, p2;
    const cv::Size image_size(size.width, size.height);
    // alpha 1: every raw pixel kept, so that the focal length (and with it
    // the depths 128 disparities span) is about the pseudo-rectified one.
    cv::stereoRectify(k1, d1, k2, d2, image_size, rotation, translation, r1, r2, p1, p2, q, cv::CALIB_ZERO_DISPARITY, 1);
    cv::initUndistortRectifyMap(k1, d1, r1, p1, image_size, CV_32FC1, left_x, left_y);
    cv::initUndistortRectifyMap(k2, d2, r2, p2, image_size, CV_32FC1, right_x, right_y);
    left_from_rectified = cv::Matx33d(r1).t();
    std::vector<cv::Point2f> raw, rectified;
    for (int v = 0; v < size.height; ++v) {
      for (int u = 0; u < size.width; ++u) raw.emplace_back(static_cast<float>(u), static_cast<float>(v));
    }
    cv::undistortPoints(raw, rectified, k1, d1, r1, p1);
    raw_to_rectified = cv::Mat(rectified).reshape(2, size.height).clone();
    // The far end's disparity, f b / z, a few short as hullmap's search starts.
    min_disparity = std::max(0, static_cast<int>(std::floor(p1.at<double>(0, 0) * rig.baselineM() / max_depth_m)) - 4);
  }

  // Depth in the raw left pixels (0 where invalid) from SGBM's disparity.
  cv::Mat1f rawDepth(const cv::Mat& disparity16) const {
    cv::Mat disparity;
    disparity16.convertTo(disparity, CV_32F, 1.0 / 16);
    cv::Mat points;
    cv::reprojectImageTo3D(disparity, points, q, true);
    cv::Mat1f depth(raw_to_rectified.rows, raw_to_rectified.cols, 0.0f);
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const cv::Point2f p = raw_to_rectified.at<cv::Point2f>(v, u);
        const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
        if (x < 0 || y < 0 || x >= points.cols || y >= points.rows) continue;
        if (disparity16.at<short>(y, x) <= (min_disparity - 1) * 16) continue;  // SGBM's invalid
        const cv::Vec3f point = points.at<cv::Vec3f>(y, x);
        const cv::Vec3d in_left = left_from_rectified * cv::Vec3d(point[0], point[1], point[2]);
        if (in_left[2] > 0 && std::isfinite(in_left[2]) && point[2] < 1e4) depth(v, u) = static_cast<float>(in_left[2]);
      }
    }
    return depth;
  }
};

struct BenchOptions {
  std::string dive = "demo-dive";
  int frames = 3;
  RefractiveStereoOptions stereo;
};

void runStereoBenchmark(const BenchOptions& options) {
  const Dive dive = readDive(options.dive);
  const fs::path root(options.dive);
  const StereoRig rig = diveRig(options.dive, dive);
  const int frames = std::min<int>(options.frames, static_cast<int>(dive.frames.size()));
  if (frames < 1) throw InputError(options.dive + ": no frames");
  const RefractiveStereo stereo(rig, options.stereo);
  const PerspectiveRectification perspective(rig, stereo.rectification().referenceDistanceM(), options.stereo.max_depth_m,
                                             rig.left.imageSize());
  const int disparities = stereo.matching().disparities;
  DepthErrors ours, sgbm_pseudo, sgbm_perspective;
  std::vector<double> ours_s, matcher_s, sgbm_s;
  MatchingWorkspace workspace;
  Progress progress("bench stereo", frames);
  for (int k = 0; k < frames; ++k) {
    const cv::Mat left = readImageFileOrThrow((root / dive.frames[k].left).string());
    const cv::Mat right = readImageFileOrThrow((root / dive.frames[k].right).string());
    const std::string truth_path = (root / "ground_truth" / "depth" / ("left_" + frameFileStem(k) + ".tiff")).string();
    const cv::Mat truth = cv::imread(truth_path, cv::IMREAD_UNCHANGED);
    if (truth.empty() || truth.type() != CV_32FC1) throw InputError(truth_path + ": no float32 ground-truth depth map");

    auto start = std::chrono::steady_clock::now();
    const StereoDepth result = stereo.compute(left, right, &workspace);
    ours_s.push_back(secondsSince(start));
    ours.add(result.depth, truth);

    const cv::Mat pseudo_left = stereo.pseudoRectified(Side::kLeft, left);
    const cv::Mat pseudo_right = stereo.pseudoRectified(Side::kRight, right);
    start = std::chrono::steady_clock::now();
    matchSemiGlobal(pseudo_left, pseudo_right, &stereo.bends(), stereo.matching(), &workspace);
    matcher_s.push_back(secondsSince(start));
    cv::Mat disparity16;
    start = std::chrono::steady_clock::now();
    openCvMatcher(stereo.matching().min_disparity, disparities)->compute(pseudo_left, pseudo_right, disparity16);
    sgbm_s.push_back(secondsSince(start));
    cv::Mat1f disparity(disparity16.size(), NAN);
    for (int y = 0; y < disparity.rows; ++y) {
      for (int x = 0; x < disparity.cols; ++x) {
        const short d = disparity16.at<short>(y, x);
        if (d > (stereo.matching().min_disparity - 1) * 16) disparity(y, x) = d / 16.0f;
      }
    }
    sgbm_pseudo.add(stereo.rawDepth(disparity), truth);

    cv::Mat rectified_left, rectified_right;
    cv::remap(greyOf(left), rectified_left, perspective.left_x, perspective.left_y, cv::INTER_LINEAR);
    cv::remap(greyOf(right), rectified_right, perspective.right_x, perspective.right_y, cv::INTER_LINEAR);
    cv::Mat perspective_disparity16;
    openCvMatcher(perspective.min_disparity, disparities)->compute(rectified_left, rectified_right, perspective_disparity16);
    sgbm_perspective.add(perspective.rawDepth(perspective_disparity16), truth);
    progress.advance();
  }
  progress.finish();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const nlohmann::json report{
      {"benchmark", "stereo"},
      {"dive", options.dive},
      {"frames", frames},
      {"image", std::to_string(rig.left.imageSize().width) + "x" + std::to_string(rig.left.imageSize().height)},
      {"disparities", disparities},
      {"depth_range_m", {options.stereo.min_depth_m, options.stereo.max_depth_m}},
      {"hullmap_curves", ours.summary()},
      {"sgbm_on_pseudo_rectified_rows", sgbm_pseudo.summary()},
      {"sgbm_on_perspective_rectification", sgbm_perspective.summary()},
      {"seconds_per_pair",
       {{"hullmap_whole_pair", median(ours_s)},
        {"hullmap_matcher_alone", median(matcher_s)},
        {"opencv_sgbm_3way", median(sgbm_s)}}},
      {"model_bytes", stereo.modelMemoryBytes()},
      {"matcher_bytes_per_pair", static_cast<double>(workspace.bytes())},
      {"peak_resident_bytes", static_cast<double>(usage.ru_maxrss) * 1024}};
  std::cout << report.dump(2) << std::endl;
}

}  // namespace

void addBenchStereoCommand(CLI::App& bench) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* command = bench.add_subcommand(
      "stereo",
      "refractive stereo beside two baselines, on a simulated dive's first frames against its ground "
      "truth, in one run: (a) OpenCV's StereoSGBM on images rectified with the perspective approximation "
      "fitted under water, (b) StereoSGBM on hullmap's pseudo-rectified images (curves taken for rows), "
      "(c) hullmap's matcher along the curves; the errors overall and per region, the times per pair "
      "(median) and memory; prints one JSON object.\n\n"
      "Example:\n  hullmap bench stereo --dive demo-dive --frames 3");
  command->add_option("--dive", options->dive, "a simulated dive folder (with ground_truth/depth)")
      ->check(CLI::ExistingDirectory)
      ->capture_default_str();
  command->add_option("--frames", options->frames, "frames to compare")->check(CLI::Range(1, 100000))->capture_default_str();
  addStereoOptions(command, &options->stereo);
  command->callback([options] { runStereoBenchmark(*options); });
}

}  // namespace hullmap::cli
