// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/subpixel_refinement.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace hullmap {
namespace {

// The solution of a x = b for a symmetric positive definite 3 x 3 `a`
// (its lower triangle read), by a factorisation a = L D L^T without
// pivoting; nothing where `a` is not positive definite (a pivot not
// above zero) or the solution not finite. Why not Eigen's LDLT: it
// pivots and checks for the general case, and with a solve per pixel
// (twice, for the slopes and per alignment step) that was a quarter of
// the refinement's time.
template <typename T>
std::optional<Eigen::Matrix<T, 3, 1>> solvePositiveDefinite(const Eigen::Matrix<T, 3, 3>& a,
                                                             const Eigen::Matrix<T, 3, 1>& b) {
  const T d0 = a(0, 0);
  if (!(d0 > 0)) return std::nullopt;
  const T l10 = a(1, 0) / d0, l20 = a(2, 0) / d0;
  const T d1 = a(1, 1) - l10 * a(1, 0);
  if (!(d1 > 0)) return std::nullopt;
  const T l21 = (a(2, 1) - l20 * a(1, 0)) / d1;
  const T d2 = a(2, 2) - l20 * a(2, 0) - l21 * l21 * d1;
  if (!(d2 > 0)) return std::nullopt;
  // L z = b, then L^T x = z / D.
  const T z0 = b(0), z1 = b(1) - l10 * z0, z2 = b(2) - l20 * z0 - l21 * z1;
  const T x2 = z2 / d2, x1 = z1 / d1 - l21 * x2, x0 = z0 / d0 - l10 * x1 - l20 * x2;
  const Eigen::Matrix<T, 3, 1> x(x0, x1, x2);
  if (!x.allFinite()) return std::nullopt;
  return x;
}

// How the disparity changes across a window: the slopes of the plane
// fitted by least squares to the matcher's disparities round a pixel.
// Fitted over the refinement's own window the slopes are noisy: on the
// demo dive the median depth error was 1.62 mm with slopes from the
// 9 x 9 px window, 1.56 mm from 17 x 17, 1.51 from 25 x 25 and 1.48 from
// 41 x 41 (the matcher alone: 1.72). So the fit spans a larger box.
//
// The fit's nine sums over the box (the box clipped by the image) are
// kept for one row of pixels at a time and moved down a strip of rows:
// each row's sums along the box's width (from that row's running totals)
// enter at the box's bottom and leave at its top. Why: whole-image
// integral images of the nine sums took 100 MB of fresh memory and a
// third of a second on one thread for a 1282 x 1110 pair; a strip's sums
// take a few hundred KB, and strips run side by side.
class DisparitySlopes {
 public:
  DisparitySlopes(const cv::Mat1f& disparity, int radius)
      : disparity_(disparity), radius_(radius), width_(disparity.cols),
        box_(static_cast<size_t>(width_) * kTerms),
        running_(static_cast<size_t>(width_ + 1) * kRowTerms) {}

  // The box sums for the pixels of row y, from scratch.
  void startAt(int y) {
    y_ = y;
    std::fill(box_.begin(), box_.end(), 0.0);
    for (int row = y - radius_; row <= y + radius_; ++row) addRow(row, +1.0);
  }
  // From one row's box sums to the next row's.
  void moveDown() {
    ++y_;
    addRow(y_ - radius_ - 1, -1.0);
    addRow(y_ + radius_, +1.0);
  }

  // The slopes at pixel (x, y_): zero where the box holds too few
  // matches or the fit is implausibly steep.
  Eigen::Vector2f at(int x) const {
    const double* s = &box_[static_cast<size_t>(x) * kTerms];
    const int x0 = std::max(x - radius_, 0), x1 = std::min(x + radius_ + 1, width_);
    const int y0 = std::max(y_ - radius_, 0), y1 = std::min(y_ + radius_ + 1, disparity_.rows);
    const double n = s[0];
    // Too few matches to tell a slope from noise: a fronto-parallel window.
    if (n < 0.25 * (x1 - x0) * (y1 - y0)) return Eigen::Vector2f::Zero();
    // The sums about (x, y): i = X - x, j = Y - y.
    const int y = y_;
    const double si = s[1] - n * x, sj = s[2] - n * y;
    const double sii = s[3] - 2.0 * x * s[1] + n * x * x, sjj = s[4] - 2.0 * y * s[2] + n * y * y;
    const double sij = s[5] - x * s[2] - y * s[1] + n * x * y;
    const double sid = s[7] - x * s[6], sjd = s[8] - y * s[6];
    Eigen::Matrix3d normal;
    normal << n, si, sj, si, sii, sij, sj, sij, sjj;
    const std::optional<Eigen::Vector3d> plane = solvePositiveDefinite(normal, Eigen::Vector3d(s[6], sid, sjd));
    // A hull's disparity changes by a fraction of a pixel per pixel;
    // steeper fits come from a depth edge inside the box.
    if (!plane || !(plane->tail<2>().cwiseAbs().maxCoeff() < 0.5)) return Eigen::Vector2f::Zero();
    return plane->tail<2>().cast<float>();
  }

 private:
  // Per box: 1, X, Y, X^2, Y^2, X Y, d, X d, Y d (over the matches in it).
  static constexpr int kTerms = 9;
  // Per row, along the box's width: 1, X, X^2, d, X d.
  static constexpr int kRowTerms = 5;

  // Row `row`'s sums along each pixel's box, times `sign`, into the box sums.
  void addRow(int row, double sign) {
    if (row < 0 || row >= disparity_.rows) return;
    // Running totals from the row's start: a box's sums are two of them apart.
    const float* d = disparity_[row];
    std::fill(running_.begin(), running_.begin() + kRowTerms, 0.0);
    for (int x = 0; x < width_; ++x) {
      const double* before = &running_[static_cast<size_t>(x) * kRowTerms];
      double* after = &running_[static_cast<size_t>(x + 1) * kRowTerms];
      const bool valid = std::isfinite(d[x]);
      const double X = x, value = valid ? d[x] : 0.0, count = valid ? 1.0 : 0.0;
      after[0] = before[0] + count;
      after[1] = before[1] + count * X;
      after[2] = before[2] + count * X * X;
      after[3] = before[3] + value;
      after[4] = before[4] + value * X;
    }
    const double Y = row;
    for (int x = 0; x < width_; ++x) {
      const double* high = &running_[static_cast<size_t>(std::min(x + radius_ + 1, width_)) * kRowTerms];
      const double* low = &running_[static_cast<size_t>(std::max(x - radius_, 0)) * kRowTerms];
      double along[kRowTerms];
      for (int t = 0; t < kRowTerms; ++t) along[t] = sign * (high[t] - low[t]);
      double* box = &box_[static_cast<size_t>(x) * kTerms];
      box[0] += along[0];
      box[1] += along[1];
      box[2] += Y * along[0];
      box[3] += along[2];
      box[4] += Y * Y * along[0];
      box[5] += Y * along[1];
      box[6] += along[3];
      box[7] += along[4];
      box[8] += Y * along[3];
    }
  }

  const cv::Mat1f& disparity_;
  int radius_, width_;
  int y_ = 0;                   // the row the box sums are for
  std::vector<double> box_;     // [x][term]
  std::vector<double> running_; // [x][row term], x from 0 to width
};

// The alignment's sums run over the window's pixels in one flat list, a
// fixed number of them at a time, each of those lanes summing its own
// share: the compiler turns the lanes into vector code (over the window's
// rows of nine pixels it did not, and that loop was most of a pair's
// time), and with the lanes fixed, not the CPU's vector width, the sums
// and so the depths are the same bytes on every target.
constexpr int kSumLanes = 8;

// The window's pixels in groups of kSumLanes. The first groups are runs of
// kSumLanes neighbours along a window row (for a window of 9 px a side,
// its columns -4 to 3): their partners lie side by side in the right
// image, so that they can be read with a few plain vector loads rather
// than a gather (see windowSums). The pixels left over (the column 4 of
// every row) follow, padded to a whole group with pixels of weight 0 (the
// centre, so that they read valid memory).
struct WindowSamples {
  std::vector<float> i, j;        // offsets from the centre pixel
  std::vector<float> weight;      // 1, or 0 for the padding
  std::vector<int> right_row;     // (j + r) rows of the right image down from the window's top row, in floats
  std::vector<int> left_offset;   // from the centre pixel in the left image, in floats
  int pixels = 0;                 // without the padding
  int run_samples = 0;            // the samples in runs along a row: the first run_samples / kSumLanes groups

  WindowSamples(int r, size_t left_stride, size_t right_stride) {
    auto add = [&](int row, int column, float w) {
      i.push_back(static_cast<float>(column));
      j.push_back(static_cast<float>(row));
      weight.push_back(w);
      right_row.push_back((row + r) * static_cast<int>(right_stride));
      left_offset.push_back(row * static_cast<int>(left_stride) + column);
    };
    const int side = 2 * r + 1, runs_per_row = side / kSumLanes, run_columns = runs_per_row * kSumLanes;
    for (int row = -r; row <= r; ++row) {
      for (int column = -r; column < -r + run_columns; ++column) add(row, column, 1);
    }
    run_samples = static_cast<int>(i.size());
    for (int row = -r; row <= r; ++row) {
      for (int column = -r + run_columns; column <= r; ++column) add(row, column, 1);
    }
    pixels = static_cast<int>(i.size());
    while (i.size() % kSumLanes != 0) add(0, 0, 0);
  }
  int count() const { return static_cast<int>(i.size()); }
};

// How far outside the right image (in columns, either side) the alignment
// may read: its image is padded by this much. A partner's column is
// checked to lie inside the image, but the loads of a run read a column
// or two either side of it, and the check's rounding may let a sample's
// right-hand neighbour be the column just past the last.
constexpr int kRightPadding = 4;

// The Gauss-Newton sums of one step: the normal equations' upper triangle
// (disparity, gain, offset; the offset's own is the pixel count) and the
// gradient.
struct AlignmentSums {
  enum { kDD, kDG, kDO, kGG, kGO, kBD, kBG, kBO, kCount };
  float value[kCount] = {};
};

// The right image's values enter as gain * (R - kMid) + offset: about
// the middle grey the gain and the offset are nearly independent, and the
// float normal equations stay well conditioned.
constexpr float kMid = 128;

// The lanes' shares of the sums, and what each sample adds to them.
template <bool kOnRows>
struct LaneSums {
  float fy, bend_rate, gain, offset;
  float lanes[AlignmentSums::kCount][kSumLanes] = {};

  // The sample `fx` of the way from a to b on its upper row and from c to
  // e on the row below (unread kOnRows), against the left pixel `left`.
  void add(int lane, float fx, float a, float b, float c, float e, float weight, float left) {
    float value, dx, dy;
    if constexpr (kOnRows) {
      value = a + fx * (b - a);
      dx = b - a;
      dy = 0;
    } else {
      // Bilinear, with its derivatives along x and y from the same four pixels.
      const float upper_value = a + fx * (b - a), lower_value = c + fx * (e - c);
      value = upper_value + fy * (lower_value - upper_value);
      dx = (b - a) + fy * ((e - c) - (b - a));
      dy = lower_value - upper_value;
    }
    const float centred = value - kMid;
    // d(residual) / d(disparity, gain, offset): moving the match to a
    // larger disparity moves it left and by bend_rate down.
    const float residual = weight * (gain * centred + offset - left);
    const float jd = weight * (gain * (bend_rate * dy - dx)), jg = weight * centred;
    lanes[AlignmentSums::kDD][lane] += jd * jd;
    lanes[AlignmentSums::kDG][lane] += jd * jg;
    lanes[AlignmentSums::kDO][lane] += jd;
    lanes[AlignmentSums::kGG][lane] += jg * jg;
    lanes[AlignmentSums::kGO][lane] += jg;
    lanes[AlignmentSums::kBD][lane] += jd * residual;
    lanes[AlignmentSums::kBG][lane] += jg * residual;
    lanes[AlignmentSums::kBO][lane] += residual;
  }

  AlignmentSums total() const {
    AlignmentSums sums;
    for (int t = 0; t < AlignmentSums::kCount; ++t) {
      for (int lane = 0; lane < kSumLanes; ++lane) sums.value[t] += lanes[t][lane];
    }
    return sums;
  }
};

// The pixel `delta` columns from `run[lane]`, for a delta of -1, 0 or 1:
// three plain loads and two blends where the lanes are vectorised.
inline float shifted(const float* run, int lane, int delta) {
  return delta < 0 ? run[lane - 1] : (delta > 0 ? run[lane + 1] : run[lane]);
}

// A run's samples step along the right image's row by 1 - slope_x per
// lane: below this slope the partner of lane k lies within a column of
// column k past lane 0's (7 of these slopes are under a column).
constexpr float kRunSlope = 0.125f;

// The sums over the window for the step from (disparity, gain, offset):
// the right image sampled bilinearly at x + i - (disparity + sx i + sy j)
// on the rows from `right_rows` (+ j + r), `fy` of the way to the next.
// kOnRows: the partners lie on the rows themselves (fy and bend_rate 0,
// as for a rig in air): the rows below are not read, for the same sums.
//
// Why runs: a gather of eight pixels costs as much as a dozen plain
// loads (on CPUs with the gather data sampling fix, several times
// that), and the gathers were most of the alignment's time. A run's
// partners are side by side, so lane k's pixel is column k, k - 1 or
// k + 1 of a row read from lane 0's partner on: the same pixels a gather
// reads, so the same sums.
template <bool kOnRows>
AlignmentSums windowSums(const WindowSamples& window, const float* __restrict left_values, const float* right_rows,
                         int right_stride, float x_minus_disparity, const Eigen::Vector2f& slope, float fy,
                         float bend_rate, float gain, float offset) {
  const float step_x = 1 - slope.x(), step_y = -slope.y();
  LaneSums<kOnRows> sums{fy, bend_rate, gain, offset};
  const int runs_end = std::abs(slope.x()) < kRunSlope ? window.run_samples : 0;
  for (int group = 0; group < window.count(); group += kSumLanes) {
    const float* __restrict si = window.i.data() + group;
    const float* __restrict sj = window.j.data() + group;
    const float* __restrict weight = window.weight.data() + group;
    const int* __restrict rows = window.right_row.data() + group;
    const float* __restrict left = left_values + group;
    // xr >= 0 (checked by the caller): truncation is the floor.
    if (group < runs_end) {
      const int first = static_cast<int>(x_minus_disparity + step_x * si[0] + step_y * sj[0]);
      const float* upper = right_rows + rows[0] + first;
      const float* lower = upper + right_stride;
#pragma omp simd
      for (int lane = 0; lane < kSumLanes; ++lane) {
        const float xr = x_minus_disparity + step_x * si[lane] + step_y * sj[lane];
        const int x0 = static_cast<int>(xr);
        const int delta = x0 - first - lane;
        const float a = shifted(upper, lane, delta), b = shifted(upper + 1, lane, delta);
        const float c = kOnRows ? 0.0f : shifted(lower, lane, delta), e = kOnRows ? 0.0f : shifted(lower + 1, lane, delta);
        sums.add(lane, xr - static_cast<float>(x0), a, b, c, e, weight[lane], left[lane]);
      }
    } else {
#pragma omp simd
      for (int lane = 0; lane < kSumLanes; ++lane) {
        const float xr = x_minus_disparity + step_x * si[lane] + step_y * sj[lane];
        const int x0 = static_cast<int>(xr);
        const int above = rows[lane] + x0;
        const float a = right_rows[above], b = right_rows[above + 1];
        const float c = kOnRows ? 0.0f : right_rows[above + right_stride];
        const float e = kOnRows ? 0.0f : right_rows[above + right_stride + 1];
        sums.add(lane, xr - static_cast<float>(x0), a, b, c, e, weight[lane], left[lane]);
      }
    }
  }
  return sums.total();
}

struct Refiner {
  const cv::Mat1f& left;
  const cv::Mat1f& right;
  const EpipolarCurves* curves;
  const SubpixelRefinementOptions& options;
  const WindowSamples& window;

  // The refined disparity at left pixel (x, y), or nullopt where the
  // alignment failed. `left_values`: scratch for the window's left pixels.
  std::optional<float> refine(int x, int y, float start, const Eigen::Vector2f& slope,
                              std::vector<float>& left_values) const {
    const int r = options.window_radius_px;
    if (x - r < 0 || y - r < 0 || x + r >= left.cols || y + r >= left.rows) return std::nullopt;
    left_values.resize(window.count());
    const float* centre = &left(y, x);
    for (int k = 0; k < window.count(); ++k) left_values[k] = centre[window.left_offset[k]];
    const auto sums = curves ? windowSums<false> : windowSums<true>;
    float disparity = start, gain = 1, offset = kMid;
    for (int iteration = 0; iteration < options.iterations; ++iteration) {
      // The partner's row offset and how it changes with the disparity,
      // at the centre: over a window the bend changes by far less than a
      // hundredth of a pixel.
      float bend = 0, bend_rate = 0;
      if (curves) {
        bend = static_cast<float>(curves->bend(x, y, disparity));
        bend_rate = static_cast<float>(curves->bend(x, y, disparity + 0.5) - curves->bend(x, y, disparity - 0.5));
      }
      // Every sample of a window row lies on the same pair of right-image
      // rows (the bend is the window's), between these columns:
      const float widest_shift = disparity + std::abs(slope.x()) * r + std::abs(slope.y()) * r;
      const float narrowest_shift = disparity - std::abs(slope.x()) * r - std::abs(slope.y()) * r;
      const float top = static_cast<float>(y - r) + bend;
      if (!(static_cast<float>(x - r) - widest_shift >= 0 && static_cast<float>(x + r) - narrowest_shift < right.cols - 1 &&
            top >= 0 && top + 2 * r < right.rows - 1)) {
        return std::nullopt;  // the window's partner leaves the right image
      }
      const int upper_row = static_cast<int>(std::floor(top));
      const AlignmentSums h = sums(window, left_values.data(), right[upper_row], static_cast<int>(right.step1()),
                                   static_cast<float>(x) - disparity, slope,
                                   top - static_cast<float>(upper_row), bend_rate, gain, offset);
      const float* v = h.value;
      using Sum = AlignmentSums;
      Eigen::Matrix3f normal;
      normal << v[Sum::kDD], v[Sum::kDG], v[Sum::kDO], v[Sum::kDG], v[Sum::kGG], v[Sum::kGO], v[Sum::kDO],
          v[Sum::kGO], static_cast<float>(window.pixels);
      const Eigen::Vector3f gradient(v[Sum::kBD], v[Sum::kBG], v[Sum::kBO]);
      const std::optional<Eigen::Vector3f> solution = solvePositiveDefinite(normal, gradient);
      if (!solution) return std::nullopt;
      const Eigen::Vector3f step = -*solution;
      disparity += step.x();
      gain += step.y();
      offset += step.z();
      if (!(std::abs(disparity - start) <= options.max_shift_px)) return std::nullopt;
      if (std::abs(step.x()) < 0.005f) break;  // a tenth of what the noise leaves
    }
    // The two cameras see one surface through like optics: a gain far
    // from one means the window matched something else.
    if (!(gain > 0.5f && gain < 2.0f)) return std::nullopt;
    return disparity;
  }
};

}  // namespace

void refineDisparities(const cv::Mat& left, const cv::Mat& right, const EpipolarCurves* curves,
                       const SubpixelRefinementOptions& options, DisparityMap& matches) {
  if (!options.enabled) return;
  const bool grey = left.type() == CV_8UC1 || left.type() == CV_16UC1;
  if (!grey || right.type() != left.type() || left.size() != right.size() || matches.disparity.size() != left.size()) {
    throw InputError(
        "sub-pixel refinement: two 8 or 16-bit grey images of one type and the disparity map's size are needed");
  }
  if (options.window_radius_px < 1 || options.slope_radius_px < 1 || options.iterations < 1 ||
      !(options.max_shift_px > 0)) {
    throw InputError("sub-pixel refinement: window and slope radii and iterations of at least 1, and a positive shift");
  }
  cv::Mat1f left_grey, right_grey;
  // In 8-bit grey levels whatever the depth: the alignment's middle grey
  // and its convergence test are in them.
  const double scale = left.depth() == CV_16U ? 1.0 / kFineGreyLevels : 1.0;
  left.convertTo(left_grey, CV_32F, scale);
  cv::Mat right_padded;
  cv::copyMakeBorder(right, right_padded, 0, 0, kRightPadding, kRightPadding, cv::BORDER_REPLICATE);
  right_padded.convertTo(right_padded, CV_32F, scale);
  right_grey = cv::Mat1f(right_padded)(cv::Rect(kRightPadding, 0, right.cols, right.rows));
  const cv::Mat1f matched = matches.disparity.clone();  // the slopes come from the matcher's values alone
  const WindowSamples window(options.window_radius_px, left_grey.step1(), right_grey.step1());
  const Refiner refiner{left_grey, right_grey, curves, options, window};
  // Strips of a fixed height whatever the threads, each starting its box
  // sums afresh, so that the sums (whose rounding depends on the rows they
  // were moved over), and with them the result, do not depend on how many
  // threads there are.
  constexpr int kStripRows = 32;
  const int strips = (matched.rows + kStripRows - 1) / kStripRows;
#pragma omp parallel
  {
    DisparitySlopes slopes(matched, options.slope_radius_px);
    std::vector<float> left_values;
#pragma omp for schedule(dynamic, 1)
    for (int strip = 0; strip < strips; ++strip) {
      const int first_row = strip * kStripRows;
      for (int y = first_row; y < std::min(first_row + kStripRows, matched.rows); ++y) {
        if (y == first_row) {
          slopes.startAt(y);
        } else {
          slopes.moveDown();
        }
        for (int x = 0; x < matched.cols; ++x) {
          const float start = matched(y, x);
          if (!std::isfinite(start)) continue;
          if (const std::optional<float> refined = refiner.refine(x, y, start, slopes.at(x), left_values)) {
            matches.disparity(y, x) = *refined;
          }
        }
      }
    }
  }
}

}  // namespace hullmap
