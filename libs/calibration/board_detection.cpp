// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration/board_detection.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "calibration/opencv_conversion.h"
#include "core/error.h"
#include "dataset/image_file.h"

namespace hullmap {
namespace {

constexpr int kSubPixHalfWindow = 5;

// The ChArUco corners between the markers found, in order of id, except
// those so near the image's edge that the saddle-point window would leave it.
void findCharucoCorners(const cv::Mat& grey, const BoardGeometry& board, std::vector<cv::Point2f>* corners,
                        std::vector<int>* ids) {
  const cv::Ptr<cv::aruco::CharucoBoard> charuco = openCvCharucoBoard(board);
  std::vector<std::vector<cv::Point2f>> marker_corners, rejected;
  std::vector<int> marker_ids;
  cv::aruco::detectMarkers(grey, charuco->dictionary, marker_corners, marker_ids,
                           cv::aruco::DetectorParameters::create(), rejected);
  if (marker_ids.empty()) return;
  // Markers missed at first, looked for where the board says they are.
  cv::aruco::refineDetectedMarkers(grey, charuco, marker_corners, marker_ids, rejected);
  std::vector<cv::Point2f> found;
  std::vector<int> found_ids;
  // A corner counts only where both markers beside it were found.
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, grey, charuco, found, found_ids, cv::noArray(),
                                       cv::noArray(), 2);
  std::vector<size_t> order(found.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return found_ids[a] < found_ids[b]; });
  const float margin = kSubPixHalfWindow + 2;
  for (size_t i : order) {
    const cv::Point2f& c = found[i];
    if (c.x < margin || c.y < margin || c.x > grey.cols - 1 - margin || c.y > grey.rows - 1 - margin) continue;
    corners->push_back(c);
    ids->push_back(found_ids[i]);
  }
}

// A ChArUco corner's saddle point. The markers begin (square - marker) / 2
// from the corner along both axes, mostly well inside cornerSubPix's
// window, and their edges would pull the saddle point: so the refinement
// runs on a copy of the window in which the markers are painted out in
// the white squares' own grey, where a homography fitted to the corner's
// detected neighbours says they are (with a pixel to spare for their
// blurred edges). Without a homography (too few neighbours), the window
// shrinks to stay clear of the markers. (OpenCV's own refinement in
// interpolateCornersCharuco left the simulator's corners 0.7 px off, a
// window clear of the markers 0.24 px on boards 20 px a square.)
cv::Point2f refineCharucoCorner(const cv::Mat& grey, const BoardGeometry& board, int id, const cv::Point2f& start,
                                const std::map<int, cv::Point2f>& found, const cv::TermCriteria& criteria) {
  const int column = id % board.inner_columns, row = id / board.inner_columns;
  const std::vector<Eigen::Vector3d> positions = boardCorners(board);
  std::vector<cv::Point2f> on_board, in_image;
  double nearest = INFINITY;  // px to the nearest neighbour along the grid: a square's side
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      if (column + dc < 0 || column + dc >= board.inner_columns || row + dr < 0 || row + dr >= board.inner_rows) continue;
      const int neighbour = id + dc + dr * board.inner_columns;
      const auto seen = found.find(neighbour);
      if (seen == found.end()) continue;
      on_board.emplace_back(positions[neighbour].x(), positions[neighbour].y());
      in_image.push_back(seen->second);
      if (std::abs(dc) + std::abs(dr) == 1) nearest = std::min(nearest, cv::norm(seen->second - start));
    }
  }
  const double clear_fraction = (board.square_m - board.marker_m) / (2 * board.square_m);
  std::vector<cv::Point2f> corner{start};
  cv::Mat homography;  // board plane (metres) -> image
  // Four points fix a homography only if no three of them line up: here a
  // 2 x 2 block; five or more must span two rows and two columns.
  std::set<float> xs, ys;
  for (const cv::Point2f& p : on_board) {
    xs.insert(p.x);
    ys.insert(p.y);
  }
  const bool determined = (on_board.size() == 4 && xs.size() == 2 && ys.size() == 2) ||
                          (on_board.size() >= 5 && xs.size() >= 2 && ys.size() >= 2);
  if (determined && std::isfinite(nearest)) homography = cv::findHomography(on_board, in_image, 0);
  if (homography.empty()) {
    // Half a pixel short of the markers, for the blur of their edges.
    const int half = std::isfinite(nearest) ? std::clamp(static_cast<int>(clear_fraction * nearest - 0.5), 2, kSubPixHalfWindow) : 2;
    cv::cornerSubPix(grey, corner, cv::Size(half, half), cv::Size(-1, -1), criteria);
    return corner[0];
  }
  // The window's patch, with room for cornerSubPix to move.
  const int reach = kSubPixHalfWindow + 3;
  const cv::Rect patch_rect = cv::Rect(cvRound(start.x) - reach, cvRound(start.y) - reach, 2 * reach + 1, 2 * reach + 1) &
                              cv::Rect(0, 0, grey.cols, grey.rows);
  cv::Mat patch = grey(patch_rect).clone();
  const cv::Matx33d image_to_board = cv::Matx33d(homography).inv();
  const double blur_margin_m = 1.0 * board.square_m / nearest;
  const double inset = (board.square_m - board.marker_m) / 2;
  std::vector<cv::Point> in_marker;
  std::vector<unsigned char> white_values;
  for (int v = 0; v < patch.rows; ++v) {
    for (int u = 0; u < patch.cols; ++u) {
      const cv::Vec3d p = image_to_board * cv::Vec3d(u + patch_rect.x, v + patch_rect.y, 1);
      const double x = p[0] / p[2], y = p[1] / p[2];
      // Squares numbered as BoardFace numbers them: corner (0, 0) is square (1, 1)'s top-left.
      const double square_x = std::floor(x / board.square_m) + 1, square_y = std::floor(y / board.square_m) + 1;
      if (static_cast<long>(square_x + square_y) % 2 == 0) continue;  // a black square
      const double a = x - (square_x - 1) * board.square_m, b = y - (square_y - 1) * board.square_m;
      const bool marker = a > inset - blur_margin_m && a < inset + board.marker_m + blur_margin_m &&
                          b > inset - blur_margin_m && b < inset + board.marker_m + blur_margin_m;
      const bool clear_white = a > blur_margin_m && a < inset - blur_margin_m && b > blur_margin_m &&
                               b < board.square_m - blur_margin_m;
      if (marker) in_marker.emplace_back(u, v);
      if (clear_white) white_values.push_back(patch.at<unsigned char>(v, u));
    }
  }
  unsigned char white = 255;
  if (!white_values.empty()) {
    std::nth_element(white_values.begin(), white_values.begin() + white_values.size() / 2, white_values.end());
    white = white_values[white_values.size() / 2];
  }
  for (const cv::Point& pixel : in_marker) patch.at<unsigned char>(pixel) = white;
  corner[0] -= cv::Point2f(static_cast<float>(patch_rect.x), static_cast<float>(patch_rect.y));
  cv::cornerSubPix(patch, corner, cv::Size(kSubPixHalfWindow, kSubPixHalfWindow), cv::Size(-1, -1), criteria);
  return corner[0] + cv::Point2f(static_cast<float>(patch_rect.x), static_cast<float>(patch_rect.y));
}

// Each corner's saddle point (cornerSubPix) in a window of 11 x 11 px: on
// the simulator's checkerboard images it takes the focal length's bias
// from +1.3 px to +0.5 px (432.05 px true), the corners' error being less
// systematic.
void refineCorners(const cv::Mat& grey, const BoardGeometry& board, const std::vector<int>& ids,
                   std::vector<cv::Point2f>* corners) {
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-4);
  if (board.kind == BoardKind::kCheckerboard) {
    cv::cornerSubPix(grey, *corners, cv::Size(kSubPixHalfWindow, kSubPixHalfWindow), cv::Size(-1, -1), criteria);
    return;
  }
  std::map<int, cv::Point2f> found;
  for (size_t k = 0; k < ids.size(); ++k) found[ids[k]] = (*corners)[k];
  for (size_t k = 0; k < ids.size(); ++k) (*corners)[k] = refineCharucoCorner(grey, board, ids[k], (*corners)[k], found, criteria);
}

}  // namespace

bool cornersFixAPose(const BoardGeometry& board, const std::vector<int>& ids) {
  if (static_cast<int>(ids.size()) < kMinimumCharucoCorners) return false;
  std::set<int> columns, rows;
  for (int id : ids) {
    columns.insert(id % board.inner_columns);
    rows.insert(id / board.inner_columns);
  }
  return columns.size() >= 3 && rows.size() >= 3;
}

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

SharedCorners sharedCorners(const BoardView& first, const BoardView& second) {
  SharedCorners shared;
  // Both lists are in order of id: merge them.
  for (size_t a = 0, b = 0; a < first.ids.size() && b < second.ids.size();) {
    if (first.ids[a] < second.ids[b]) {
      ++a;
    } else if (second.ids[b] < first.ids[a]) {
      ++b;
    } else {
      shared.ids.push_back(first.ids[a]);
      shared.first.push_back(first.corners[a++]);
      shared.second.push_back(second.corners[b++]);
    }
  }
  return shared;
}

std::optional<BoardView> findBoard(const cv::Mat& grey, const BoardGeometry& board) {
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  if (board.kind == BoardKind::kCheckerboard) {
    // EXHAUSTIVE searches harder for small or distant boards; ACCURACY
    // upsamples the image for sub-pixel corners.
    if (!cv::findChessboardCornersSB(grey, cv::Size(board.inner_columns, board.inner_rows), corners,
                                     cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY)) {
      return std::nullopt;
    }
    ids = allCornerIds(board);
  } else {
    findCharucoCorners(grey, board, &corners, &ids);
    if (!cornersFixAPose(board, ids)) return std::nullopt;
  }
  refineCorners(grey, board, ids, &corners);
  BoardView view;
  view.size = ImageSize{grey.cols, grey.rows};
  view.ids = std::move(ids);
  for (const cv::Point2f& corner : corners) view.corners.emplace_back(corner.x, corner.y);
  return view;
}

void numberHalfTurnedBoardsAlike(std::vector<std::optional<BoardView>>& views, const BoardGeometry& board) {
  if (!board.looksAlikeTurnedHalfRound()) return;
  const double steep = std::cos(60.0 * M_PI / 180);  // rows within 30 degrees of the vertical
  std::optional<Eigen::Vector2d> previous_row;
  for (std::optional<BoardView>& view : views) {
    if (!view) continue;
    // The first row, from the first corner to the last one of the row.
    const Eigen::Vector2d row = view->corners[board.inner_columns - 1] - view->corners[0];
    bool turn;
    if (std::abs(row.x()) >= steep * row.norm()) {
      turn = row.x() < 0;
    } else {
      turn = previous_row ? row.dot(*previous_row) < 0 : row.y() < 0;
    }
    // A checkerboard's corners are all there, in order of id: half round,
    // corner k is corner n - 1 - k.
    if (turn) std::reverse(view->corners.begin(), view->corners.end());
    previous_row = turn ? Eigen::Vector2d(-row) : row;
  }
}

BoardDetections detectBoards(const std::string& folder, const BoardGeometry& board,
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
    std::optional<BoardView> view = findBoard(eightBitChannel(*image, channel == Channel::kBlue ? 0 : channel == Channel::kGreen ? 1 : 2), board);
    if (!view) {
      problems[k] = board.kind == BoardKind::kCharuco
                        ? "too little of the " + board.description() + " found (at least " +
                              std::to_string(kMinimumCharucoCorners) + " corners over three rows and columns)"
                        : "no " + board.description() + " found";
      continue;
    }
    view->image = path;
    detections.views[k] = std::move(*view);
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
  numberHalfTurnedBoardsAlike(detections.views, board);
  return detections;
}

}  // namespace hullmap
