// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/depth_map_file.h"

#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/dive.h"
#include "dataset/image_codecs.h"

namespace hullmap {
namespace {

// The map decoded, or the reason it cannot be (`problem`); of any size
// where `width` is negative.
cv::Mat decodeMap(const std::string& path, int width, int height, std::string& problem) {
  std::string bytes;
  try {
    bytes = readFile(path);
  } catch (const InputError&) {
    problem = "cannot be read";
    return {};
  }
  // A TIFF starts "II*\0" or "MM\0*"; anything else is not a map, and the
  // decoder need not be asked (it would print its own complaints).
  const bool tiff = bytes.size() >= 4 && (bytes.compare(0, 4, std::string("II*\0", 4)) == 0 ||
                                          bytes.compare(0, 4, std::string("MM\0*", 4)) == 0);
  if (!tiff) {
    problem = "is not a TIFF file";
    return {};
  }
  const cv::Mat image = decodeTiff(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), problem);
  if (!problem.empty()) return {};
  if (image.type() != CV_32FC1) {
    problem = "is not a one-channel float32 image";
  } else if (width >= 0 && (image.cols != width || image.rows != height)) {
    problem = "is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", the rig's camera " +
              std::to_string(width) + "x" + std::to_string(height);
  }
  return problem.empty() ? image : cv::Mat();
}

}  // namespace

std::string depthMapStem(const std::string& folder, size_t frame) {
  return (std::filesystem::path(folder) / ("left_" + frameFileStem(frame))).string();
}

std::string depthMapFileProblem(const std::string& path, int width, int height) {
  std::string problem;
  decodeMap(path, width, height, problem);
  return problem;
}

cv::Mat1f readDepthMapFile(const std::string& path) { return readDepthMapFile(path, -1, -1); }

cv::Mat1f readDepthMapFile(const std::string& path, int width, int height) {
  std::string problem;
  const cv::Mat map = decodeMap(path, width, height, problem);
  if (!problem.empty()) throw InputError(path + ": " + problem);
  return map;
}

}  // namespace hullmap
