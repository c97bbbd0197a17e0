// SPDX-License-Identifier: GPL-3.0-or-later
#include "calibration_report.h"

#include <opencv2/imgproc.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/image_codecs.h"
#include "heat_map.h"

namespace hullmap::cli {

double writeCornerCoveragePng(const std::string& path, const std::vector<BoardView>& views, const ImageSize& size,
                              const std::string& title, ExistingFile existing) {
  constexpr int kColumns = 8, kRows = 6;
  cv::Mat3b canvas(size.height, size.width, cv::Vec3b(40, 40, 40));
  std::vector<int> counts(kColumns * kRows, 0);
  for (const BoardView& view : views) {
    for (const Eigen::Vector2d& corner : view.corners) {
      const int column = std::clamp(static_cast<int>((corner.x() + 0.5) * kColumns / size.width), 0, kColumns - 1);
      const int row = std::clamp(static_cast<int>((corner.y() + 0.5) * kRows / size.height), 0, kRows - 1);
      ++counts[row * kColumns + column];
    }
  }
  int covered = 0;
  for (int row = 0; row < kRows; ++row) {
    for (int column = 0; column < kColumns; ++column) {
      const cv::Rect cell(column * size.width / kColumns, row * size.height / kRows, size.width / kColumns,
                          size.height / kRows);
      if (counts[row * kColumns + column] == 0) {
        canvas(cell).setTo(cv::Vec3b(40, 40, 140));  // BGR: red, no corners here
      } else {
        ++covered;
      }
      cv::rectangle(canvas, cell, cv::Scalar(90, 90, 90), 1);
    }
  }
  for (const BoardView& view : views) {
    for (const Eigen::Vector2d& corner : view.corners) {
      cv::circle(canvas, cv::Point(static_cast<int>(std::lround(corner.x())), static_cast<int>(std::lround(corner.y()))),
                 std::max(1, size.width / 400), cv::Scalar(80, 230, 80), cv::FILLED);
    }
  }
  const double fraction = static_cast<double>(covered) / (kColumns * kRows);
  const double scale = std::max(0.4, size.width / 1600.0);
  const std::string caption = title + ": " + std::to_string(views.size()) + " images, " +
                              std::to_string(static_cast<int>(std::lround(100 * fraction))) +
                              "% of cells hold corners (red: none)";
  cv::putText(canvas, caption, cv::Point(10, static_cast<int>(30 * scale)), cv::FONT_HERSHEY_SIMPLEX, scale,
              cv::Scalar(255, 255, 255), std::max(1, static_cast<int>(scale * 2)), cv::LINE_AA);
  writeFileAtomically(path, encodePng(canvas, PngContent::kChart), existing);
  return fraction;
}

double writeResidualMapPng(const std::string& path, const std::vector<CornerResidual>& residuals,
                           const ImageSize& size, const std::string& title, ExistingFile existing) {
  constexpr int kCell = 32;
  ImageField field;
  field.step_px = kCell;
  field.columns = (size.width + kCell - 1) / kCell;
  field.rows = (size.height + kCell - 1) / kCell;
  std::vector<double> sums(field.columns * field.rows, 0);
  std::vector<int> counts(field.columns * field.rows, 0);
  double squares = 0;
  for (const CornerResidual& residual : residuals) {
    const int column = std::clamp(static_cast<int>((residual.pixel.x() + 0.5) / kCell), 0, field.columns - 1);
    const int row = std::clamp(static_cast<int>((residual.pixel.y() + 0.5) / kCell), 0, field.rows - 1);
    sums[row * field.columns + column] += residual.error_px;
    ++counts[row * field.columns + column];
    squares += residual.error_px * residual.error_px;
  }
  for (size_t k = 0; k < sums.size(); ++k) {
    field.values.push_back(counts[k] ? static_cast<float>(sums[k] / counts[k]) : NAN);
  }
  const double rms = residuals.empty() ? NAN : std::sqrt(squares / residuals.size());
  char caption[160];
  std::snprintf(caption, sizeof caption, "%s: mean reprojection error per 32 px cell, RMS %.3f px", title.c_str(), rms);
  writeHeatMapPng(path, field, caption, "px", existing);
  return rms;
}

}  // namespace hullmap::cli
