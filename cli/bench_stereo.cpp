// SPDX-License-Identifier: GPL-3.0-or-later
//
// `hullmap bench stereo`: hullmap's refractive stereo beside the
// baselines users reach for today and beside itself with one thing
// changed, on a simulated dive's frames against its ground truth, in one
// run:
// (a) OpenCV's StereoSGBM on images rectified with the perspective
//     approximation (a pinhole with k1 k2 p1 p2 k3) fitted under water;
// (b) OpenCV's StereoSGBM on hullmap's pseudo-rectified images, taking the
//     epipolar curves for rows (its depth from hullmap's exact model);
// (c) hullmap: semi-global matching along the curves;
// (d) hullmap's matcher along the rows of the pseudo-rectified images (the
//     bend ignored; the depth still from the exact model): what the curves
//     are worth;
// (e) hullmap's matcher on (a)'s rectification, its depth from the
//     perspective approximation: what the refractive model is worth.
// (c), (d) and (e) share the census, the penalties and every filter; every
// method sees the same luminance (each colour through its own channel's
// map, then averaged; StereoSGBM, which takes 8 bits only, rounded to
// whole grey levels). Each method is scored on all its pixels and on the
// pixels every method returned, so that a method that returns only its
// easy pixels gains nothing by it.

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "calibration/opencv_conversion.h"
#include "camera/perspective_approximation.h"
#include "bench_stereo.h"
#include "commands.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/robust_statistics.h"
#include "dataset/depth_map_file.h"
#include "dataset/image_file.h"
#include "dataset/loaded_dive.h"
#include "dense_stereo/refractive_stereo.h"
#include "dense_stereo/search_bounds.h"
#include "depth_errors.h"
#include "process_memory.h"
#include "stereo/covisibility.h"
#include "stereo_options.h"

namespace hullmap::cli {
namespace {

namespace fs = std::filesystem;
using Side = PseudoRectification::Side;

// The median of each frame's `numerators[k] / denominators[k]`.
double medianRatio(const std::vector<double>& numerators, const std::vector<double>& denominators) {
  std::vector<double> ratios(numerators.size());
  for (size_t k = 0; k < ratios.size(); ++k) ratios[k] = numerators[k] / denominators[k];
  return median(ratios);
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The largest bend of the epipolar curves over the disparities searched:
// how far off the rows a matcher along rows looks.
double largestBend(const BendTable* bends) {
  double largest = 0;
  if (bends) {
    for (float bend : bends->values) largest = std::max(largest, std::abs(static_cast<double>(bend)));
  }
  return largest;
}

// OpenCV's StereoSGBM as its documentation suggests it for one channel:
// 5 x 5 blocks, P1 = 8 x 25, P2 = 32 x 25, the three-way mode; its levels
// a multiple of 16, as it requires.
cv::Ptr<cv::StereoSGBM> openCvMatcher(int min_disparity, int disparities) {
  return cv::StereoSGBM::create(min_disparity, (disparities + 15) / 16 * 16, 5, 8 * 25, 32 * 25, 1, 0, 10, 100, 2,
                                cv::StereoSGBM::MODE_SGBM_3WAY);
}

// StereoSGBM takes 8-bit images only: hullmap's 16-bit fine grey
// (kFineGreyLevels) rounded to whole grey levels.
cv::Mat eightBit(const cv::Mat& fine) {
  cv::Mat image;
  fine.convertTo(image, CV_8U, 1.0 / kFineGreyLevels);
  return image;
}

// Baseline (a): the perspective approximation's rectification, its maps
// (per colour channel, into one rectified frame, as the pseudo-rectified
// images are made) and the way back from raw left pixels.
struct PerspectiveRectification {
  // [side][channel], OpenCV's order (blue, green, red)
  std::array<ColourRemapTables, 2> maps;
  std::array<cv::Mat1b, 2> matchable;  // left, right: the rectified pixels that can be matched (search_bounds.h)
  cv::Mat q;               // disparity -> rectified 3D
  cv::Matx33d left_from_rectified;
  cv::Mat raw_to_rectified;  // CV_32FC2: each raw left pixel in the rectified image
  int min_disparity = 0;

  PerspectiveRectification(const StereoRig& rig, double fit_distance_m, double max_depth_m, const ImageSize& size,
                           const SemiGlobalOptions& matching) {
    const PerspectiveApproximation left = PerspectiveApproximation::fit(rig.left, fit_distance_m);
    const PerspectiveApproximation right = PerspectiveApproximation::fit(rig.right, fit_distance_m);
    auto matrices = [](const Lens& lens) {
      return std::pair{cameraMatrix(lens.intrinsics()), distortionVector(lens.distortion())};
    };
    const auto [k1, d1] = matrices(left.lens(Channel::kGreen));
    const auto [k2, d2] = matrices(right.lens(Channel::kGreen));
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
    for (const auto& [index, channel] : {std::pair{0, Channel::kBlue}, std::pair{1, Channel::kGreen}, std::pair{2, Channel::kRed}}) {
      const auto [left_k, left_d] = matrices(left.lens(channel));
      const auto [right_k, right_d] = matrices(right.lens(channel));
      cv::initUndistortRectifyMap(left_k, left_d, r1, p1, image_size, CV_32FC1, maps[0][index].first, maps[0][index].second);
      cv::initUndistortRectifyMap(right_k, right_d, r2, p2, image_size, CV_32FC1, maps[1][index].first,
                                  maps[1][index].second);
    }
    for (int side = 0; side < 2; ++side) {
      matchable[side] = matchablePixels(maps[side][1].first, maps[side][1].second, size, matching);
    }
    left_from_rectified = cv::Matx33d(r1).t();
    std::vector<cv::Point2f> raw, rectified;
    for (int v = 0; v < size.height; ++v) {
      for (int u = 0; u < size.width; ++u) raw.emplace_back(static_cast<float>(u), static_cast<float>(v));
    }
    // The fitted distortion inverted by OpenCV's fixed-point iteration: its
    // default five steps left up to 240 px of error in this rig's corners
    // (the fit's distortion is strong there), which handed corner pixels
    // the depths of other pixels and credited this baseline with a corner
    // completeness it did not have. Iterated to a hundredth of a pixel,
    // then each result projected back through the fitted lens: a pixel
    // that does not come back to within a tenth of a pixel gets no depth.
    cv::undistortPoints(raw, rectified, k1, d1, r1, p1,
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 0.01));
    const cv::Matx33d to_ray = cv::Matx33d(r1).t() * cv::Matx33d(p1(cv::Rect(0, 0, 3, 3))).inv();
    std::vector<cv::Point3f> rays;
    rays.reserve(rectified.size());
    for (const cv::Point2f& p : rectified) {
      const cv::Vec3d ray = to_ray * cv::Vec3d(p.x, p.y, 1.0);
      rays.emplace_back(static_cast<float>(ray[0] / ray[2]), static_cast<float>(ray[1] / ray[2]), 1.0f);
    }
    std::vector<cv::Point2f> back;
    cv::projectPoints(rays, cv::Vec3d::all(0), cv::Vec3d::all(0), k1, d1, back);
    for (size_t i = 0; i < raw.size(); ++i) {
      if (!(cv::norm(back[i] - raw[i]) <= 0.1)) rectified[i] = cv::Point2f(-1, -1);  // rawDepth skips it
    }
    raw_to_rectified = cv::Mat(rectified).reshape(2, size.height).clone();
    // The far end's disparity, f b / z, a few short as hullmap's search starts.
    min_disparity = std::max(0, static_cast<int>(std::floor(p1.at<double>(0, 0) * rig.baselineM() / max_depth_m)) - 4);
  }

  // A raw image rectified as RefractiveStereo::pseudoRectified makes its
  // images: each colour through its own channel's map, then averaged.
  cv::Mat rectified(Side side, const cv::Mat& raw) const {
    return remappedLuminance(raw, maps[side == Side::kLeft ? 0 : 1]);
  }

  // Depth in the raw left pixels (0 where invalid) from a disparity map
  // in the rectified geometry (NaN where invalid), as f b / d would have it.
  cv::Mat1f rawDepth(const cv::Mat1f& disparity) const {
    cv::Mat points;
    cv::reprojectImageTo3D(disparity, points, q, true);
    cv::Mat1f depth(raw_to_rectified.rows, raw_to_rectified.cols, 0.0f);
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const cv::Point2f p = raw_to_rectified.at<cv::Point2f>(v, u);
        const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
        if (x < 0 || y < 0 || x >= points.cols || y >= points.rows || !std::isfinite(disparity(y, x))) continue;
        const cv::Vec3f point = points.at<cv::Vec3f>(y, x);
        const cv::Vec3d in_left = left_from_rectified * cv::Vec3d(point[0], point[1], point[2]);
        if (in_left[2] > 0 && std::isfinite(in_left[2]) && point[2] < 1e4) depth(v, u) = static_cast<float>(in_left[2]);
      }
    }
    return depth;
  }
};

// StereoSGBM's fixed-point disparities as floats, NaN where it found none
// (it marks them with min_disparity - 1).
cv::Mat1f disparityOfSgbm(const cv::Mat& disparity16, int min_disparity) {
  cv::Mat1f disparity(disparity16.size(), NAN);
  for (int y = 0; y < disparity.rows; ++y) {
    for (int x = 0; x < disparity.cols; ++x) {
      const short d = disparity16.at<short>(y, x);
      if (d > (min_disparity - 1) * 16) disparity(y, x) = d / 16.0f;
    }
  }
  return disparity;
}

// The methods compared, in the JSON's order and names.
enum Method { kCurves, kRows, kPerspective, kSgbmPseudo, kSgbmPerspective, kMethods };
constexpr const char* kMethodNames[kMethods] = {
    "hullmap_curves", "hullmap_rows_of_pseudo_rectified", "hullmap_on_perspective_rectification",
    "sgbm_on_pseudo_rectified_rows", "sgbm_on_perspective_rectification"};

struct BenchOptions {
  std::string dive = "demo-dive";
  int frames = 3;
  RefractiveStereoOptions stereo;
};

void runStereoBenchmark(const BenchOptions& options) {
  // Through the one validating reader: what `dive check` refuses is refused here too.
  const LoadedDive loaded = loadDive(options.dive);
  printWarnings(loaded.warnings);
  const Dive& dive = loaded.dive;
  const StereoRig& rig = loaded.rig;
  const fs::path root(options.dive);
  const int frames = std::min<int>(options.frames, static_cast<int>(dive.frames.size()));
  if (frames < 1) throw InputError(options.dive + ": no frames");
  const RefractiveStereo stereo(rig, options.stereo);
  const PerspectiveRectification perspective(rig, stereo.rectification().referenceDistanceM(), options.stereo.max_depth_m,
                                             rig.left.imageSize(), stereo.matching());
  const int disparities = stereo.matching().disparities;
  SemiGlobalOptions on_perspective = stereo.matching();
  on_perspective.min_disparity = perspective.min_disparity;
  DepthErrors all[kMethods], common[kMethods];
  std::vector<double> ours_s, matcher_s, rows_s, sgbm_s;
  MatchingWorkspace workspace;
  Progress progress("bench stereo", frames);
  auto readTruth = [&](const std::string& side, int k) {
    const std::string path = (root / "ground_truth" / "depth" / (side + "_" + frameFileStem(k) + ".tiff")).string();
    return readDepthMapFile(path);
  };
  auto timed = [](std::vector<double>& seconds, auto&& work) {
    const auto start = std::chrono::steady_clock::now();
    auto result = work();
    seconds.push_back(secondsSince(start));
    return result;
  };
  for (int k = 0; k < frames; ++k) {
    const cv::Mat left = loaded.readImage(k, true);
    const cv::Mat right = loaded.readImage(k, false);
    const cv::Mat1f truth = readTruth("left", k);
    const cv::Mat1b covisible = covisibleMask(rig, truth, readTruth("right", k));

    cv::Mat1f depth[kMethods];
    depth[kCurves] = timed(ours_s, [&] { return stereo.compute(left, right, &workspace); }).depth;
    const cv::Mat pseudo_left = stereo.pseudoRectified(Side::kLeft, left);
    const cv::Mat pseudo_right = stereo.pseudoRectified(Side::kRight, right);
    timed(matcher_s, [&] { return matchSemiGlobal(pseudo_left, pseudo_right, stereo.bends(), stereo.matching(), &workspace); });
    DisparityMap rows =
        timed(rows_s, [&] { return matchSemiGlobal(pseudo_left, pseudo_right, nullptr, stereo.matching(), &workspace); });
    keepMatchesSearchedInsideThePictures(rows, stereo.matchable(Side::kLeft), stereo.matchable(Side::kRight), nullptr,
                                         stereo.matching());
    refineDisparities(pseudo_left, pseudo_right, nullptr, stereo.refinement(), rows);
    depth[kRows] = stereo.rawDepth(rows.disparity);
    const cv::Mat sgbm_left = eightBit(pseudo_left), sgbm_right = eightBit(pseudo_right);
    const cv::Mat sgbm16 = timed(sgbm_s, [&] {
      cv::Mat disparity16;
      openCvMatcher(stereo.matching().min_disparity, disparities)->compute(sgbm_left, sgbm_right, disparity16);
      return disparity16;
    });
    depth[kSgbmPseudo] = stereo.rawDepth(disparityOfSgbm(sgbm16, stereo.matching().min_disparity));

    const cv::Mat rectified_left = perspective.rectified(Side::kLeft, left);
    const cv::Mat rectified_right = perspective.rectified(Side::kRight, right);
    DisparityMap on_rectified = matchSemiGlobal(rectified_left, rectified_right, nullptr, on_perspective, &workspace);
    keepMatchesSearchedInsideThePictures(on_rectified, perspective.matchable[0], perspective.matchable[1], nullptr,
                                         on_perspective);
    refineDisparities(rectified_left, rectified_right, nullptr, stereo.refinement(), on_rectified);
    depth[kPerspective] = perspective.rawDepth(on_rectified.disparity);
    cv::Mat perspective16;
    openCvMatcher(perspective.min_disparity, disparities)
        ->compute(eightBit(rectified_left), eightBit(rectified_right), perspective16);
    depth[kSgbmPerspective] = perspective.rawDepth(disparityOfSgbm(perspective16, perspective.min_disparity));

    // The pixels every method returned.
    cv::Mat1b returned_by_all(truth.size(), static_cast<unsigned char>(255));
    for (const cv::Mat1f& method_depth : depth) returned_by_all &= method_depth > 0;
    for (int m = 0; m < kMethods; ++m) {
      all[m].add(depth[m], truth, &covisible);
      cv::Mat1f on_common(truth.size(), 0.0f);
      depth[m].copyTo(on_common, returned_by_all);
      common[m].add(on_common, truth, &covisible);
    }
    progress.advance();
  }
  progress.finish();
  nlohmann::json report{
      {"benchmark", "stereo"},
      {"dive", options.dive},
      {"frames", frames},
      {"image", std::to_string(rig.left.imageSize().width) + "x" + std::to_string(rig.left.imageSize().height)},
      {"disparities", disparities},
      {"depth_range_m", {options.stereo.min_depth_m, options.stereo.max_depth_m}},
      {"largest_bend_px", largestBend(stereo.bends())},
      {"seconds_per_pair",
       {{"hullmap_whole_pair", median(ours_s)},
        {"hullmap_matcher_alone", median(matcher_s)},
        {"hullmap_matcher_along_rows", median(rows_s)},
        {"opencv_sgbm_3way", median(sgbm_s)}}},
      // Each frame's two times side by side: a machine that slows down for
      // a while (a neighbour on the host) slows both.
      {"matcher_over_sgbm_per_frame", medianRatio(matcher_s, sgbm_s)},
      {"model_bytes", stereo.modelMemoryBytes()},
      {"matcher_bytes_per_pair", static_cast<double>(workspace.bytes())},
      {"peak_resident_bytes", peakResidentBytes()}};
  for (int m = 0; m < kMethods; ++m) {
    report[kMethodNames[m]] = all[m].summary();
    report["common_pixels"][kMethodNames[m]] = common[m].summary();
  }
  std::cout << report.dump(2) << std::endl;
}

}  // namespace

void addBenchStereoCommand(CLI::App& bench) {
  auto options = std::make_shared<BenchOptions>();
  CLI::App* command = bench.add_subcommand(
      "stereo",
      "refractive stereo beside two baselines and two ablations of itself, on a simulated dive's first "
      "frames against its ground truth, in one run: (a) OpenCV's StereoSGBM on images rectified with the "
      "perspective approximation fitted under water, (b) StereoSGBM on hullmap's pseudo-rectified images "
      "(curves taken for rows), (c) hullmap's matcher along the curves, (d) hullmap's matcher along the "
      "rows of the pseudo-rectified images, (e) hullmap's matcher on (a)'s rectification; the errors "
      "overall and per region, on all pixels and on the pixels all methods returned (common_pixels), "
      "with the completeness over the covisible pixels; the times per pair (median) and memory; prints "
      "one JSON object.\n\n"
      "Example:\n  hullmap bench stereo --dive demo-dive --frames 3");
  command->add_option("--dive", options->dive, "a simulated dive folder (with ground_truth/depth)")
      ->check(CLI::ExistingDirectory)
      ->capture_default_str();
  command->add_option("--frames", options->frames, "frames to compare")->check(CLI::Range(1, 100000))->capture_default_str();
  addStereoOptions(command, &options->stereo);
  command->callback([options] { runStereoBenchmark(*options); });
}

}  // namespace hullmap::cli
