// SPDX-License-Identifier: GPL-3.0-or-later
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <future>
#include <memory>

#include "commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/output_check.h"
#include "dataset/dive.h"
#include "dataset/image_file.h"
#include "dense_stereo/refractive_stereo.h"
#include "heat_map.h"
#include "stereo_dive.h"
#include "stereo_options.h"

namespace hullmap::cli {
namespace {

struct PairOptions {
  std::string rig = "default";
  std::string left, right;
  std::string output;  // DEPTH.tiff
  std::string ply;
  RefractiveStereoOptions stereo;
};

// "depth.tiff" -> "depth_confidence.tiff", "depth.png".
std::string besideWithSuffix(const std::string& path, const std::string& suffix, const std::string& extension) {
  const std::filesystem::path file(path);
  return (file.parent_path() / (file.stem().string() + suffix + extension)).string();
}

// A binary PLY of the left camera's points (left camera frame, m) coloured
// by the left image: each valid pixel's water ray at its depth.
void writePointCloud(const std::string& path, const RefractiveStereo& stereo, const cv::Mat1f& depth,
                     const cv::Mat& left_image) {
  cv::Mat colour = left_image;
  if (colour.depth() == CV_16U) colour.convertTo(colour, CV_8U, 1.0 / 257);
  std::string body;
  long count = 0;
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      if (!(depth(v, u) > 0)) continue;
      const std::optional<Ray> ray =
          stereo.rectification().rig().left.backproject(Eigen::Vector2d(u, v), Channel::kGreen);
      if (!ray) continue;
      const std::optional<Eigen::Vector3d> point = ray->pointAtZ(depth(v, u));
      if (!point) continue;
      const float xyz[3] = {static_cast<float>(point->x()), static_cast<float>(point->y()), static_cast<float>(point->z())};
      unsigned char rgb[3];
      if (colour.channels() >= 3) {
        const unsigned char* bgr = colour.ptr<unsigned char>(v) + u * colour.channels();
        rgb[0] = bgr[2];
        rgb[1] = bgr[1];
        rgb[2] = bgr[0];
      } else {
        rgb[0] = rgb[1] = rgb[2] = colour.at<unsigned char>(v, u);
      }
      body.append(reinterpret_cast<const char*>(xyz), sizeof(xyz));
      body.append(reinterpret_cast<const char*>(rgb), sizeof(rgb));
      ++count;
    }
  }
  const std::string header = "ply\nformat binary_little_endian 1.0\ncomment hullmap stereo pair: left camera frame, metres\n"
                             "element vertex " + std::to_string(count) +
                             "\nproperty float x\nproperty float y\nproperty float z\n"
                             "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  writeFileAtomically(path, header + body, ExistingFile::kKeep);
}

void runPair(const PairOptions& options) {
  const std::string extension = std::filesystem::path(options.output).extension().string();
  if (extension != ".tiff" && extension != ".tif") throw InputError(options.output + ": --out must name a .tiff file");
  const std::string confidence_path = besideWithSuffix(options.output, "_confidence", ".tiff");
  const std::string preview_path = besideWithSuffix(options.output, "", ".png");
  if (options.ply == options.output || options.ply == confidence_path || options.ply == preview_path) {
    throw InputError(options.ply + ": --ply names a file the depth map's outputs take");
  }
  // Every output checked before any work: a path that cannot be written
  // fails now, with nothing written.
  for (const std::string& path : {options.output, confidence_path, preview_path, options.ply}) {
    if (path.empty()) continue;
    try {
      checkNewFile(path);
    } catch (const InputError& error) {
      throw InputError(std::string(error.what()) + "; choose another --out or --ply");
    }
  }
  const LoadedRig loaded = loadRigAndWarn(options.rig);
  // The two images decoded side by side (a 1282 x 1110 PNG takes 60 ms).
  std::future<cv::Mat> right_image = std::async(std::launch::async, readImageFileOrThrow, options.right);
  const cv::Mat left = readImageFileOrThrow(options.left), right = right_image.get();
  const ImageSize& size = loaded.rig.left.imageSize();
  for (const auto& [path, image] : {std::pair{options.left, left}, std::pair{options.right, right}}) {
    if (image.cols != size.width || image.rows != size.height) {
      throw InputError(path + ": is " + std::to_string(image.cols) + " x " + std::to_string(image.rows) +
                       " px, the rig's cameras " + std::to_string(size.width) + " x " + std::to_string(size.height) + " px");
    }
  }
  const auto start = std::chrono::steady_clock::now();
  std::fprintf(stderr, "stereo pair: pseudo-rectifying and fitting the epipolar curves\n");
  const RefractiveStereo stereo(loaded.rig, options.stereo);
  const double nearest = stereo.nearestDepthM();
  if (nearest > options.stereo.min_depth_m * 1.001) {
    std::fprintf(stderr, "stereo pair: %d disparities reach %.3f m, not --min-depth-m %.3f m; add --disparities for nearer\n",
                 stereo.matching().disparities, nearest, options.stereo.min_depth_m);
  }
  std::fprintf(stderr, "stereo pair: matching %d disparities from %d\n", stereo.matching().disparities,
               stereo.matching().min_disparity);
  const StereoDepth result = stereo.compute(left, right);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  long valid = 0;
  for (int v = 0; v < result.depth.rows; ++v) {
    for (int u = 0; u < result.depth.cols; ++u) valid += result.depth(v, u) > 0;
  }
  // The two TIFFs encoded and written beside the preview (each file
  // written whole or not at all).
  std::future<void> depth_file = std::async(std::launch::async, [&] {
    writeImageFile(options.output, result.depth, ExistingFile::kKeep);
  });
  std::future<void> confidence_file = std::async(std::launch::async, [&] {
    writeImageFile(confidence_path, result.confidence, ExistingFile::kKeep);
  });
  ImageField field{result.depth.cols, result.depth.rows, 1, {}};
  field.values.reserve(result.depth.total());
  for (int v = 0; v < result.depth.rows; ++v) {
    for (int u = 0; u < result.depth.cols; ++u) field.values.push_back(result.depth(v, u) > 0 ? result.depth(v, u) : NAN);
  }
  writeHeatMapPng(preview_path, field, "depth (colours span the 5th to 95th percentile)", "m", ExistingFile::kKeep,
                  HeatMapScale::kOwnRange);
  depth_file.get();
  confidence_file.get();
  if (!options.ply.empty()) writePointCloud(options.ply, stereo, result.depth, left);
  std::printf("%s: depth for %.1f %% of the pixels in %.2f s (confidence %s, preview %s%s%s)\n", options.output.c_str(),
              100.0 * valid / result.depth.total(), seconds, confidence_path.c_str(), preview_path.c_str(),
              options.ply.empty() ? "" : ", points ", options.ply.c_str());
}

}  // namespace

void addStereoCommands(CLI::App& app) {
  auto dive = std::make_shared<StereoDiveOptions>();
  CLI::App* stereo = app.add_subcommand(
      "stereo",
      "dense refractive stereo: the depth map of every frame of a dive (stereo DIVE --out DIR), or of one pair "
      "(stereo pair). Per frame DIR/left_FRAME.tiff (float32, z in the left camera frame in metres, 0 = invalid) "
      "and DIR/left_FRAME_confidence.tiff; two frames at a time; frames already done are skipped.\n\n"
      "Example:\n  hullmap stereo demo-dive --out demo-dive/stereo/depth");
  stereo->require_subcommand(0, 1);
  stereo->add_option("dive", dive->dive, "the dive folder")->check(CLI::ExistingDirectory);
  stereo->add_option("--out", dive->output, "the folder of depth maps (made if missing; frames in it are kept)");
  addStereoOptions(stereo, &dive->stereo);
  stereo->callback([stereo, dive] {
    if (!stereo->get_subcommands().empty()) return;
    if (dive->dive.empty() || dive->output.empty()) throw InputError("stereo: give a dive folder and --out, or use `stereo pair`");
    runStereoDive(*dive);
  });
  auto o = std::make_shared<PairOptions>();
  CLI::App* pair = stereo->add_subcommand(
      "pair",
      "the depth map of one stereo pair: both images pseudo-rectified through the rig's exact refractive "
      "model, semi-global matching along the epipolar curves (census costs, 8 paths, left-right check, "
      "speckle filter), each pixel's depth from the exact model. Writes DEPTH.tiff (float32, z in the left "
      "camera frame in metres, 0 = invalid, the raw left image's pixels), DEPTH_confidence.tiff (0 to 1), "
      "DEPTH.png (a heat map) and with --ply a coloured point cloud. A rig whose indices are all 1 is an "
      "in-air pinhole pair.\n\n"
      "Example:\n  hullmap stereo pair --rig demo-dive/rig.json --left demo-dive/left/000000.png "
      "--right demo-dive/right/000000.png --out depth.tiff --ply cloud.ply");
  pair->add_option("--rig", o->rig, "rig file, or 'default'")->capture_default_str();
  pair->add_option("--left", o->left, "left image (PNG or JPEG)")->required();
  pair->add_option("--right", o->right, "right image")->required();
  pair->add_option("--out", o->output, "depth map to write (TIFF; must not exist)")->required();
  pair->add_option("--ply", o->ply, "coloured point cloud to write (PLY; must not exist)");
  addStereoOptions(pair, &o->stereo);
  pair->callback([o] { runPair(*o); });
}

}  // namespace hullmap::cli
