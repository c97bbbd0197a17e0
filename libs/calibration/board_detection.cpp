// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/board_detection.h"

#include <algorithm>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "dataset/image_file.h"

namespace hullmap {
namespace {

// One 8-bit channel of a colour image (OpenCV's order: blue, green, red),
// or the grey image itself, of either depth. Green by default: the channel
// the camera model is referred to, free of the red and blue fringes a port adds.
cv::Mat toGrey8(const cv::Mat& image, Channel channel) {
  cv::Mat grey;
  if (image.channels() >= 3) {
    cv::extractChannel(image, grey, channel == Channel::kBlue ? 0 : channel == Channel::kGreen ? 1 : 2);
  } else {
    grey = image;
  }
  if (grey.depth() == CV_16U) grey.convertTo(grey, CV_8U, 1.0 / 257);
  return grey;
}

}  // namespace

void requireOnePairPerImage(size_t left_images, size_t right_images) {
  if (left_images != right_images) {
    throw InputError("the left folder holds " + std::to_string(left_images) + " images and the right " +
                     std::to_string(right_images) + ": pairs are matched by their order");
  }
}

int BoardDetections::found() const {
  int count = 0;
  for (const std::optional<BoardView>& view : views) count += view.has_value();
  return count;
}

std::optional<std::vector<Eigen::Vector2d>> findCheckerboard(const cv::Mat& grey, const CheckerboardGeometry& board) {
  std::vector<cv::Point2f> corners;
  const cv::Size pattern(board.inner_columns, board.inner_rows);
  // EXHAUSTIVE searches harder for small or distant boards; ACCURACY
  // upsamples the image for sub-pixel corners.
  if (!cv::findChessboardCornersSB(grey, pattern, corners, cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY)) {
    return std::nullopt;
  }
  // A saddle-point refinement in a 11 x 11 px window: on the simulator's
  // calibration images it takes the focal length's bias from +1.3 px to
  // +0.5 px (432.05 px true), the corners' error being less systematic.
  cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-4));
  std::vector<Eigen::Vector2d> result;
  result.reserve(corners.size());
  for (const cv::Point2f& corner : corners) result.emplace_back(corner.x, corner.y);
  return result;
}

BoardDetections detectBoards(const std::string& folder, const CheckerboardGeometry& board,
                             const std::optional<ImageSize>& expected_size, Channel channel) {
  const std::vector<std::filesystem::path> images = listImageFiles(folder);
  BoardDetections detections;
  detections.views.resize(images.size());
  std::vector<std::string> problems(images.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (size_t k = 0; k < images.size(); ++k) {
    const std::string path = images[k].string();
    std::string problem;
    const std::optional<cv::Mat> image = readImageFile(path, &problem);
    if (!image) {
      problems[k] = problem;
      continue;
    }
    const ImageSize size{image->cols, image->rows};
    if (expected_size && (size.width != expected_size->width || size.height != expected_size->height)) {
      problems[k] = "is " + std::to_string(size.width) + " x " + std::to_string(size.height) + " px, the others " +
                    std::to_string(expected_size->width) + " x " + std::to_string(expected_size->height) + " px";
      continue;
    }
    std::optional<std::vector<Eigen::Vector2d>> corners = findCheckerboard(toGrey8(*image, channel), board);
    if (!corners) {
      problems[k] = "no " + std::to_string(board.inner_columns) + " x " + std::to_string(board.inner_rows) +
                    " checkerboard found";
      continue;
    }
    detections.views[k] = BoardView{path, size, std::move(*corners)};
  }
  // Without a size to expect, the size most images have: a calibration
  // is of one sensor.
  if (!expected_size) {
    std::map<std::pair<int, int>, int> counts;
    for (const std::optional<BoardView>& view : detections.views) {
      if (view) ++counts[{view->size.width, view->size.height}];
    }
    if (!counts.empty()) {
      const auto common = std::max_element(counts.begin(), counts.end(),
                                           [](const auto& a, const auto& b) { return a.second < b.second; })->first;
      for (size_t k = 0; k < images.size(); ++k) {
        std::optional<BoardView>& view = detections.views[k];
        if (view && std::make_pair(view->size.width, view->size.height) != common) {
          problems[k] = "is " + std::to_string(view->size.width) + " x " + std::to_string(view->size.height) +
                        " px, most images " + std::to_string(common.first) + " x " + std::to_string(common.second) +
                        " px";
          view.reset();
        }
      }
    }
  }
  for (size_t k = 0; k < images.size(); ++k) {
    if (!problems[k].empty()) detections.skipped.push_back({images[k].string(), problems[k]});
  }
  return detections;
}

}  // namespace hullmap
