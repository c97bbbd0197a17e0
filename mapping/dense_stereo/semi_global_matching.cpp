// SPDX-License-Identifier: GPL-3.0-or-later
#include "dense_stereo/semi_global_matching.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <thread>
#include <vector>

#include "core/error.h"
#include "dense_stereo/census.h"
#include "dense_stereo/large_buffer.h"

// The path sweeps are vector code: with AVX2 a vector holds 16 disparities'
// path costs, twice SSE2's, with AVX-512 32. Where the CPU has them, the
// clone built for them runs.
// The costs have versions written for AVX-512 (with its popcount) and AVX2
// beside the plain one (function multiversioning: the loader picks the
// version the CPU runs). A build for an older target keeps only the
// versions it has (HULLMAP_WIDEST_VECTOR_VERSION, set in
// mapping/CMakeLists.txt: 4 AVX-512, 3 AVX2, 1 neither).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && HULLMAP_WIDEST_VECTOR_VERSION >= 3
#include <immintrin.h>
#define HULLMAP_X86_VERSIONS 1
#define HULLMAP_DEFAULT_VERSION __attribute__((target("default")))
#if HULLMAP_WIDEST_VECTOR_VERSION >= 4
#define HULLMAP_VECTOR_CLONES __attribute__((target_clones("arch=x86-64-v4", "avx2", "default")))
#define HULLMAP_AVX512_VERSION 1
#else
#define HULLMAP_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#define HULLMAP_AVX512_VERSION 0
#endif
#else
#define HULLMAP_VECTOR_CLONES
#define HULLMAP_X86_VERSIONS 0
#define HULLMAP_AVX512_VERSION 0
#define HULLMAP_DEFAULT_VERSION
#endif

namespace hullmap {

// In a workspace kept between pairs, the path sums and the matching
// costs, [y][x][d], left uninitialised until written: zeroing them first
// took a sixth of a pair's time, and fresh pages from the kernel (cleared
// by it) a fifth, hence kept between pairs. Without a workspace the
// sweeps keep a block of rows at a time instead (sweepOwnHalf).
struct MatchingWorkspace::Buffers {
  cv::Mat left_smooth, right_smooth;  // the images blurred, written by GaussianBlur only
  CensusImage left_census, right_census;
  std::vector<std::uint64_t> padded_right_census;  // see PaddedCensus
  size_t voxels = 0;
  std::optional<LargeBuffer<std::uint16_t>> sums;
  std::optional<LargeBuffer<std::uint8_t>> costs;
  cv::Mat1s disparity16;  // the winners in 16ths, for the speckle filter

  void reserve(size_t needed) {
    if (needed <= voxels) return;
    sums.reset();
    costs.reset();
    sums.emplace(needed);
    costs.emplace(needed);
    voxels = needed;
  }
};

MatchingWorkspace::MatchingWorkspace() : buffers_(std::make_unique<Buffers>()) {}
MatchingWorkspace::~MatchingWorkspace() = default;
size_t MatchingWorkspace::bytes() const { return buffers_->voxels * (sizeof(std::uint16_t) + sizeof(std::uint8_t)); }

namespace {

// Costs are kept in quarter bits (a blend of two rows' Hamming distances
// is fractional): a 63-bit census needs 252 of 255.
constexpr int kCostScale = 4;
static_assert(CensusImage::kBits * kCostScale <= 255, "costs are bytes");
// The blend's weight in 64ths: within two quarter bits of the exact blend
// at the very worst (rows 63 bits apart), a fraction of that as a rule.
constexpr int kBlendSteps = 64;
constexpr std::int16_t kWall = 0x3fff;  // beyond the disparity range: never the minimum

// The right image's census with its first and last rows repeated
// kPaddingRows times, so that the two rows a cost blends are always
// neighbours in memory and need no clamping.
struct PaddedCensus {
  static constexpr int kPaddingRows = 8;
  int width, height;
  const std::uint64_t* bits;  // from the first padding row

  // In `storage`, which it resizes.
  PaddedCensus(const CensusImage& census, std::vector<std::uint64_t>& storage)
      : width(census.width), height(census.height) {
    storage.resize(static_cast<size_t>(census.height + 2 * kPaddingRows) * census.width);
#pragma omp parallel for schedule(static)
    for (int r = 0; r < height + 2 * kPaddingRows; ++r) {
      const std::uint64_t* source = census.row(std::clamp(r - kPaddingRows, 0, height - 1));
      std::copy(source, source + width, storage.begin() + static_cast<std::ptrdiff_t>(r) * width);
    }
    bits = storage.data();
  }
};

// The per-row scratch of the costs: the rows its matches lie on at every
// node column (rowCosts), and per disparity the offset of the upper right
// row blended and the lower one's weight.
struct CostRowScratch {
  std::vector<float> row_targets;
  std::vector<int> upper_row, lower_weight;
};

// One cost: the Hamming distances of `centre` to the right pixel `upper`
// and the one below it (width further on), blended with the lower one's
// weight (in 64ths), in quarter bits: (h0 (64 - w) + h1 w) / 16, rounded.
inline std::uint8_t blendedCost(std::uint64_t centre, const std::uint64_t* upper, int width, int weight) {
  const int h0 = __builtin_popcountll(centre ^ upper[0]);
  const int h1 = __builtin_popcountll(centre ^ upper[width]);
  const auto blend = static_cast<unsigned>(h0 * kBlendSteps + (h1 - h0) * weight);  // never negative
  return static_cast<std::uint8_t>((blend + kBlendSteps / kCostScale / 2) / (kBlendSteps / kCostScale));
}

// The costs of one left pixel (census `centre`) at disparities 0 to
// searched - 1: blendedCost of the right pixel match[upper[d] - d] with
// weight weights[d].
HULLMAP_DEFAULT_VERSION
void blendedCosts(std::uint64_t centre, const std::uint64_t* __restrict match, const int* __restrict upper,
                  const int* __restrict weights, int width, int searched, std::uint8_t* __restrict out) {
  for (int d = 0; d < searched; ++d) out[d] = blendedCost(centre, match + (upper[d] - d), width, weights[d]);
}

#if HULLMAP_X86_VERSIONS
// The vector versions blend with shifts: by 6 for the 64ths, by 4 for quarter bits.
static_assert(kBlendSteps == 64 && kCostScale == 4, "the vector versions' shifts");

// The Hamming distances of four 64-bit lanes to `centres`: a popcount is
// the sum of the nibbles' counts, looked up in a table of 16 (a byte shuffle).
__attribute__((target("avx2"))) inline __m256i hammingDistances(__m256i pixels, __m256i centres) {
  const __m256i nibble_counts = _mm256_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4,  //
                                                 0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4);
  const __m256i low_nibbles = _mm256_set1_epi8(0x0f);
  const __m256i differ = _mm256_xor_si256(pixels, centres);
  const __m256i low = _mm256_and_si256(differ, low_nibbles);
  const __m256i high = _mm256_and_si256(_mm256_srli_epi16(differ, 4), low_nibbles);
  const __m256i byte_counts =
      _mm256_add_epi8(_mm256_shuffle_epi8(nibble_counts, low), _mm256_shuffle_epi8(nibble_counts, high));
  return _mm256_sad_epu8(byte_counts, _mm256_setzero_si256());
}

// The same, four disparities at a time with AVX2: the right pixels of four
// disparities on one row lie side by side (in reverse order), one load;
// where the row changes among them, a gather.
__attribute__((target("avx2")))
void blendedCosts(std::uint64_t centre, const std::uint64_t* __restrict match, const int* __restrict upper,
                  const int* __restrict weights, int width, int searched, std::uint8_t* __restrict out) {
  const __m256i centres = _mm256_set1_epi64x(static_cast<long long>(centre));
  const __m128i lane_steps = _mm_setr_epi32(0, 1, 2, 3);
  int d = 0;
  for (; d + 4 <= searched; d += 4) {
    const __m128i rows = _mm_loadu_si128(reinterpret_cast<const __m128i*>(upper + d));
    __m256i above, below;
    if (_mm_movemask_epi8(_mm_cmpeq_epi32(rows, _mm_shuffle_epi32(rows, 0))) == 0xffff) {
      const std::uint64_t* last = match + (upper[d] - d - 3);  // disparity d + 3's pixel
      above = _mm256_permute4x64_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(last)), 0x1b);
      below = _mm256_permute4x64_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(last + width)), 0x1b);
    } else {
      const __m128i offsets = _mm_sub_epi32(rows, _mm_add_epi32(_mm_set1_epi32(d), lane_steps));
      above = _mm256_i32gather_epi64(reinterpret_cast<const long long*>(match), offsets, 8);
      below = _mm256_i32gather_epi64(reinterpret_cast<const long long*>(match + width), offsets, 8);
    }
    const __m256i h0 = hammingDistances(above, centres), h1 = hammingDistances(below, centres);
    const __m256i w = _mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(weights + d)));
    const __m256i blend = _mm256_add_epi64(_mm256_slli_epi64(h0, 6), _mm256_mul_epi32(_mm256_sub_epi64(h1, h0), w));
    const __m256i quarter_bits = _mm256_srli_epi64(_mm256_add_epi64(blend, _mm256_set1_epi64x(8)), 4);
    // Each lane's low byte, the four side by side in one 32-bit store.
    const __m256i low_bytes = _mm256_shuffle_epi8(
        quarter_bits, _mm256_setr_epi8(0, 8, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1,  //
                                       0, 8, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1));
    const int four = _mm_cvtsi128_si32(_mm_unpacklo_epi16(_mm256_castsi256_si128(low_bytes),
                                                          _mm256_extracti128_si256(low_bytes, 1)));
    std::memcpy(out + d, &four, sizeof four);
  }
  for (; d < searched; ++d) out[d] = blendedCost(centre, match + (upper[d] - d), width, weights[d]);  // the last few
}

#endif

#if HULLMAP_AVX512_VERSION
// The same, eight disparities at a time with AVX-512, whose popcount is
// one instruction per eight pixels. (GCC 12's AVX-512 intrinsics start
// from an undefined vector, and it warns about it: a known false alarm.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
__attribute__((target("avx512f,avx512vpopcntdq")))
void blendedCosts(std::uint64_t centre, const std::uint64_t* __restrict match, const int* __restrict upper,
                  const int* __restrict weights, int width, int searched, std::uint8_t* __restrict out) {
  const __m512i centres = _mm512_set1_epi64(static_cast<long long>(centre));
  const __m512i reverse = _mm512_setr_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  const __m256i lane_steps = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  int d = 0;
  for (; d + 8 <= searched; d += 8) {
    const __m256i rows = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(upper + d));
    __m512i above, below;
    if (_mm256_movemask_epi8(_mm256_cmpeq_epi32(rows, _mm256_set1_epi32(upper[d]))) == -1) {
      const std::uint64_t* last = match + (upper[d] - d - 7);  // disparity d + 7's pixel
      above = _mm512_permutexvar_epi64(reverse, _mm512_loadu_si512(last));
      below = _mm512_permutexvar_epi64(reverse, _mm512_loadu_si512(last + width));
    } else {
      const __m256i offsets = _mm256_sub_epi32(rows, _mm256_add_epi32(_mm256_set1_epi32(d), lane_steps));
      above = _mm512_i32gather_epi64(offsets, match, 8);
      below = _mm512_i32gather_epi64(offsets, match + width, 8);
    }
    const __m512i h0 = _mm512_popcnt_epi64(_mm512_xor_si512(above, centres));
    const __m512i h1 = _mm512_popcnt_epi64(_mm512_xor_si512(below, centres));
    const __m512i w = _mm512_cvtepi32_epi64(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(weights + d)));
    const __m512i blend = _mm512_add_epi64(_mm512_slli_epi64(h0, 6), _mm512_mul_epi32(_mm512_sub_epi64(h1, h0), w));
    const __m512i quarter_bits = _mm512_srli_epi64(_mm512_add_epi64(blend, _mm512_set1_epi64(8)), 4);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out + d), _mm512_cvtepi64_epi8(quarter_bits));
  }
  for (; d < searched; ++d) out[d] = blendedCost(centre, match + (upper[d] - d), width, weights[d]);  // the last few
}
#pragma GCC diagnostic pop
#endif

// The costs of row y, [x][d]; disparity index d is the disparity first + d.
HULLMAP_VECTOR_CLONES
void rowCosts(const CensusImage& left, const PaddedCensus& right, const BendTable* bends, int first, int disparities,
              int y, CostRowScratch& scratch, std::uint8_t* costs) {
  const std::uint8_t outside = CensusImage::kBits * kCostScale;  // a match left of the right image: the worst cost
  const int width = left.width, height = left.height;
  constexpr int kPadding = PaddedCensus::kPaddingRows;
  std::vector<int>& upper_row = scratch.upper_row;
  std::vector<int>& lower_weight = scratch.lower_weight;
  upper_row.resize(disparities);
  lower_weight.resize(disparities);
  // The padded row each disparity's match lies on, in kBlendSteps-ths of
  // a row (rounded: plus half a step, then truncated, for a target that
  // is never negative), kept inside the padding: per node column,
  // interpolated linearly between them.
  const float lowest = 0.5f, highest = static_cast<float>((height + 2 * kPadding - 2) * kBlendSteps) + 0.5f;
  if (bends) {
    // Interpolated between node rows.
    const int node_row = std::min(y / bends->cell_px, bends->rows - 2);
    const float fy = std::min(1.0f, static_cast<float>(y - node_row * bends->cell_px) / bends->cell_px);
    scratch.row_targets.resize(static_cast<size_t>(bends->columns) * disparities);
    for (int c = 0; c < bends->columns; ++c) {
      const float* above = bends->at(c, node_row);
      const float* below = bends->at(c, node_row + 1);
      float* targets = &scratch.row_targets[static_cast<size_t>(c) * disparities];
      for (int d = 0; d < disparities; ++d) {
        const float bend = (1 - fy) * above[d] + fy * below[d];
        targets[d] = std::clamp((static_cast<float>(y + kPadding) + bend) * kBlendSteps + 0.5f, lowest, highest);
      }
    }
  } else {
    std::fill(upper_row.begin(), upper_row.end(), (y + kPadding) * width);
    std::fill(lower_weight.begin(), lower_weight.end(), 0);
  }
  const std::uint64_t* left_row = left.row(y);
  const std::uint64_t* right_bits = right.bits;
  for (int x = 0; x < width; ++x) {
    if (bends) {
      const int c = std::min(x / bends->cell_px, bends->columns - 2);
      const float fx = std::min(1.0f, static_cast<float>(x - c * bends->cell_px) / bends->cell_px);
      const float* __restrict targets = &scratch.row_targets[static_cast<size_t>(c) * disparities];
      const float* __restrict next = targets + disparities;  // the next node column's
      int* __restrict upper = upper_row.data();
      int* __restrict weights = lower_weight.data();
      for (int d = 0; d < disparities; ++d) {
        // Never negative: unsigned, for a shift and a mask.
        const auto target = static_cast<unsigned>(static_cast<int>(targets[d] + fx * (next[d] - targets[d])));
        upper[d] = static_cast<int>(target / kBlendSteps) * width;
        weights[d] = static_cast<int>(target % kBlendSteps);
      }
    }
    // Restricted pointers: a byte store may alias anything, and the loop
    // would otherwise reload every pointer after each one.
    std::uint8_t* __restrict out = costs + static_cast<size_t>(x) * disparities;
    const int* __restrict upper = upper_row.data();
    const int* __restrict weights = lower_weight.data();
    const std::uint64_t* __restrict match = right_bits + (x - first);  // match[upper[d] - d]: the upper row's pixel
    const int searched = std::clamp(x - first + 1, 0, disparities);  // the right pixel x - first - d >= 0
    blendedCosts(left_row[x], match, upper, weights, width, searched, out);
    std::fill(out + searched, out + disparities, outside);
  }
}

// P2 lowered across an intensity edge, never to P1 or below.
inline int jumpPenalty(int p1, int p2, int intensity_step) {
  return std::max(p1 + kCostScale, p2 * 16 / (16 + intensity_step));
}

// Path costs of a row of pixels (or of one), every disparity with a wall
// at [-1] and [disparities] (never the minimum), and each pixel's minimum;
// in one block of memory, zero to begin with.
class PathRows {
 public:
  PathRows(int pixels, int disparities)
      : stride_(disparities + 2), values_(static_cast<size_t>(pixels) * stride_, 0), minima_(pixels, 0) {
    for (int x = 0; x < pixels; ++x) {
      values_[static_cast<size_t>(x) * stride_] = kWall;
      values_[static_cast<size_t>(x + 1) * stride_ - 1] = kWall;
    }
  }
  std::int16_t* values(int x) { return values_.data() + static_cast<size_t>(x) * stride_ + 1; }
  const std::int16_t* values(int x) const { return values_.data() + static_cast<size_t>(x) * stride_ + 1; }
  std::int16_t& minimum(int x) { return minima_[x]; }
  std::int16_t minimum(int x) const { return minima_[x]; }

  // Its values and minima as one run of numbers, for a copy kept elsewhere.
  size_t storedSize() const { return values_.size() + minima_.size(); }
  std::int16_t* storeTo(std::int16_t* out) const {
    return std::copy(minima_.begin(), minima_.end(), std::copy(values_.begin(), values_.end(), out));
  }
  const std::int16_t* loadFrom(const std::int16_t* in) {
    std::copy(in, in + values_.size(), values_.begin());
    std::copy(in + values_.size(), in + storedSize(), minima_.begin());
    return in + storedSize();
  }

 private:
  int stride_;
  std::vector<std::int16_t> values_, minima_;
};

// A path sum and its disparity in one number, so that a plain minimum
// (which vectorises) finds the smallest sum and, of equal ones, the first
// disparity.
inline std::uint32_t sumAndDisparity(std::uint16_t sum, int d) { return static_cast<std::uint32_t>(sum) << 16 | d; }
constexpr std::uint32_t kNoWinner = std::numeric_limits<std::uint32_t>::max();

// The smallest of sums[begin, end), or the largest int for an empty range.
inline int smallestSum(const std::uint16_t* sums, int begin, int end) {
  std::uint16_t smallest = std::numeric_limits<std::uint16_t>::max();
  for (int d = begin; d < end; ++d) smallest = std::min(smallest, sums[d]);
  return begin < end ? smallest : std::numeric_limits<int>::max();
}

// The winners of one row and their checks, from its aggregated costs
// (`sums`, [x][d]) and its matching costs, with the sweep's scratch.
struct WinnerScratch {
  std::vector<std::uint32_t> right_winner;  // per right pixel
  std::vector<std::uint32_t> candidates;    // per disparity of one left pixel
};
struct RowOutput {
  float* disparity;
  float* confidence;
  short* disparity16;
};
HULLMAP_VECTOR_CLONES
void chooseRowWinners(const std::uint16_t* sums, const std::uint8_t* costs, int width, int first, int disparities,
                      const SemiGlobalOptions& options, WinnerScratch& scratch, RowOutput out) {
  // Each right pixel's winner: left pixel x at disparity d matches right
  // pixel x - first - d, so each left pixel updates a run of right ones.
  std::vector<std::uint32_t>& right_winner = scratch.right_winner;
  right_winner.assign(width, kNoWinner);
  scratch.candidates.resize(disparities);
  for (int x = first; x < width; ++x) {
    const std::uint16_t* sum = sums + static_cast<size_t>(x) * disparities;
    const int searched = std::min(disparities, x - first + 1);
    std::uint32_t* __restrict candidates = scratch.candidates.data();
    for (int d = 0; d < searched; ++d) candidates[d] = sumAndDisparity(sum[d], d);
    std::uint32_t* __restrict winner = right_winner.data() + (x - first);  // winner[-d]: right pixel x - first - d
#pragma GCC ivdep
    for (int d = 0; d < searched; ++d) winner[-d] = std::min(winner[-d], candidates[d]);
  }
  for (int x = 0; x < width; ++x) {
    const std::uint16_t* sum = sums + static_cast<size_t>(x) * disparities;
    const std::uint8_t* cost = costs + static_cast<size_t>(x) * disparities;
    // Near the left edge the larger disparities would match pixels left of
    // the right image: the surface such a pixel sees may be out of the right
    // camera's view, and the best of the disparities left is then a wrong
    // match that the other checks often let through (on the demo dive, the
    // left columns' errors of up to 480 %). Only a whole search counts.
    const int searched = std::min(disparities, x - first + 1);
    if (searched < disparities) continue;
    std::uint32_t smallest = kNoWinner;
    int cost_total = 0;
    for (int d = 0; d < searched; ++d) {
      smallest = std::min(smallest, sumAndDisparity(sum[d], d));
      cost_total += cost[d];
    }
    const int best = static_cast<int>(smallest & 0xffff);
    if (best == 0 || best == searched - 1) continue;  // at the end of the range: no V to fit, likely beyond it
    const int second = std::min(smallestSum(sum, 0, best - 1), smallestSum(sum, best + 2, searched));
    if (second == std::numeric_limits<int>::max()) continue;  // nothing to be unique against
    if (!(sum[best] < (1 - options.uniqueness) * second)) continue;
    if (cost_total / searched - cost[best] < options.least_cost_contrast * kCostScale) continue;
    const int xr = x - first - best;
    if (xr < 0 || right_winner[xr] == kNoWinner || std::abs(static_cast<int>(right_winner[xr] & 0xffff) - best) > 1) {
      continue;
    }
    // The sub-disparity minimum of a V through the three costs round the
    // best (equiangular fit): census costs grow like |d - d0|, and a
    // parabola through them pulls the minimum to the whole disparity.
    const double below = sum[best - 1], at = sum[best], above = sum[best + 1];
    const double rise = std::max(below, above) - at;
    const double offset = rise > 0 ? std::clamp(0.5 * (below - above) / rise, -0.5, 0.5) : 0.0;
    out.disparity[x] = static_cast<float>(first + best + offset);
    out.confidence[x] = second > 0 ? std::clamp(1.0f - static_cast<float>(at) / second, 0.0f, 1.0f) : 0.0f;
    out.disparity16[x] = static_cast<short>(std::lround(16 * (first + best + offset)));
  }
}

// One step of two paths at a pixel, path p from `in[p]` (its previous
// pixel, with a wall at [-1] and [disparities]) to `out[p]`:
// L(p, d) = C(p, d) + min(L(p - r, d), L(p - r, d -+ 1) + P1, min L(p - r) + P2) - min L(p - r),
// `jump[p]` being min L(p - r) + P2; `smallest[p]` gets min L(p). Two
// paths a pass: the costs are read once for both, and the vector
// registers still hold all their values (with four a pass they spilled,
// with one a pass the costs were read four times). The four paths of
// a sweep are summed as they go: the first pair starts `partial`; the
// second adds it and writes the four paths' sum to the other sweep's
// `stored` (kStore) or, with the other sweep's four `stored` added, the
// eight paths' sum to the row's totals (kTotal). A sweep that only
// carries its paths on sums nothing (kNone).
enum class PathSum { kNone, kStart, kStore, kTotal };
struct TwoPaths {
  const std::int16_t* in[2];
  std::int16_t in_min[2], jump[2];
  std::int16_t* out[2];
  std::int16_t smallest[2];
};
template <PathSum kSum>
inline void stepTwoPaths(const std::uint8_t* __restrict cost, TwoPaths& paths, std::int16_t p1, int disparities,
                         std::uint16_t* __restrict partial, std::uint16_t* __restrict stored,
                         std::uint16_t* __restrict total) {
  const std::int16_t* __restrict in0 = paths.in[0];
  const std::int16_t* __restrict in1 = paths.in[1];
  std::int16_t* __restrict out0 = paths.out[0];
  std::int16_t* __restrict out1 = paths.out[1];
  const std::int16_t min0 = paths.in_min[0], min1 = paths.in_min[1];
  const std::int16_t jump0 = paths.jump[0], jump1 = paths.jump[1];
  std::int16_t smallest0 = kWall, smallest1 = kWall;
#pragma GCC ivdep
  for (int d = 0; d < disparities; ++d) {
    const std::int16_t c = cost[d];
    const auto v0 = static_cast<std::int16_t>(
        c + std::min(std::min(in0[d], static_cast<std::int16_t>(std::min(in0[d - 1], in0[d + 1]) + p1)), jump0) - min0);
    const auto v1 = static_cast<std::int16_t>(
        c + std::min(std::min(in1[d], static_cast<std::int16_t>(std::min(in1[d - 1], in1[d + 1]) + p1)), jump1) - min1);
    out0[d] = v0;
    out1[d] = v1;
    smallest0 = std::min(smallest0, v0);
    smallest1 = std::min(smallest1, v1);
    // Each path at most 252 + P2: 16 bits hold eight.
    const auto pair = static_cast<std::uint16_t>(v0 + v1);
    if constexpr (kSum == PathSum::kStart) partial[d] = pair;
    if constexpr (kSum == PathSum::kStore) stored[d] = static_cast<std::uint16_t>(partial[d] + pair);
    if constexpr (kSum == PathSum::kTotal) total[d] = static_cast<std::uint16_t>(partial[d] + pair + stored[d]);
  }
  paths.smallest[0] = smallest0;
  paths.smallest[1] = smallest1;
}

// Everything the sweeps read.
struct SweepContext {
  const CensusImage& left_census;
  const PaddedCensus& right_census;
  const BendTable* bends;
  const cv::Mat& left;        // the left image, for the penalties' edges
  int width, height, disparities, first;
  int p1, p2;                 // in cost units
  const SemiGlobalOptions& options;
};

// What the sweeps write: each row's winners.
struct SweepOutput {
  cv::Mat1f& disparity;
  cv::Mat1f& confidence;
  cv::Mat1s& disparity16;
  RowOutput row(int y) const { return {disparity.ptr<float>(y), confidence.ptr<float>(y), disparity16.ptr<short>(y)}; }
};

// Four of the eight paths (Hirschmüller 2008), row after row down the
// image (down = +1) or up it: along the row in the sweep's direction, and
// from the previous row straight and along both diagonals. For each
// disparity L(p, d) = C(p, d) + min(L(p - r, d), L(p - r, d -+ 1) + P1,
// min L(p - r) + P2) - min L(p - r). Its state between rows is the last
// row's values of the three paths that come from it (the path along a row
// starts afresh at each); a copy of it lets the sweep start again there.
class PathSweep {
 public:
  PathSweep(const SweepContext& context, int down)
      : context_(context),
        down_(down),
        first_row_(down > 0 ? 0 : context.height - 1),
        previous_(3, PathRows(context.width, context.disparities)),
        current_(previous_),
        start_(1, context.disparities),
        along_(1, context.disparities),
        along_next_(1, context.disparities),
        partial_(context.disparities) {}

  int down() const { return down_; }
  // Its state (previous_) as one run of numbers, and back.
  size_t stateSize() const { return previous_.size() * previous_[0].storedSize(); }
  void saveState(std::int16_t* out) const {
    for (const PathRows& path : previous_) out = path.storeTo(out);
  }
  void restoreState(const std::int16_t* in) {
    for (PathRows& path : previous_) in = path.loadFrom(in);
  }

  // Row y, the next in the sweep's direction (or the first, or the one
  // after a restored state), with its matching costs ([x][d]). kStore
  // writes the four paths' sums to `stored_row`; kTotal adds those the
  // other sweep stored there and writes the eight paths' to `total_row`.
  // (Inlined into each caller's vector versions.)
  template <PathSum kSum>
  [[gnu::always_inline]] inline void stepRow(int y, const std::uint8_t* row_costs, std::uint16_t* stored_row,
                                     std::uint16_t* total_row) {
    const int width = context_.width, disparities = context_.disparities, p1 = context_.p1, p2 = context_.p2;
    const int down = down_, first_x = down > 0 ? 0 : width - 1;
    const bool first_row = y == first_row_;
    // In whole 8-bit grey levels, whatever the image's depth (the penalty's
    // scale, jumpPenalty, is in them).
    const cv::Mat& left = context_.left;
    const bool fine = left.depth() == CV_16U;
    auto intensity = [&](int x, int row) {
      return fine ? left.at<std::uint16_t>(row, x) / kFineGreyLevels : left.at<unsigned char>(row, x);
    };
    PathRows* previous = previous_.data();
    PathRows* current = current_.data();
    for (int x = first_x; x >= 0 && x < width; x += down) {
      const std::uint8_t* cost = row_costs + static_cast<size_t>(x) * disparities;
      // Where each path comes from (its values and minimum) and goes to;
      // a path that starts at a pixel (at the image's edge) comes from a
      // row of zeros, for which the step gives L = C.
      const std::int16_t* from[4];
      std::int16_t from_minimum[4];
      int jump[4];
      from[0] = x == first_x ? start_.values(0) : along_.values(0);
      from_minimum[0] = x == first_x ? start_.minimum(0) : along_.minimum(0);
      jump[0] = x == first_x ? 0 : jumpPenalty(p1, p2, std::abs(intensity(x, y) - intensity(x - down, y)));
      for (int path = 0; path < 3; ++path) {
        // From the previous row (above going down, below going up): left of x, at x, right of it.
        const int from_x = x + (path - 1);
        const bool starts = first_row || from_x < 0 || from_x >= width;
        from[path + 1] = starts ? start_.values(0) : previous[path].values(from_x);
        from_minimum[path + 1] = starts ? start_.minimum(0) : previous[path].minimum(from_x);
        jump[path + 1] = starts ? 0 : jumpPenalty(p1, p2, std::abs(intensity(x, y) - intensity(from_x, y - down)));
      }
      std::int16_t* to[4] = {along_next_.values(0), current[0].values(x), current[1].values(x), current[2].values(x)};
      std::int16_t* to_minimum[4] = {&along_next_.minimum(0), &current[0].minimum(x), &current[1].minimum(x),
                                     &current[2].minimum(x)};
      std::uint16_t* stored = stored_row ? stored_row + static_cast<size_t>(x) * disparities : nullptr;
      std::uint16_t* total = total_row ? total_row + static_cast<size_t>(x) * disparities : nullptr;
      if constexpr (kSum == PathSum::kTotal) {
        // The other sweep wrote these sums a while ago, perhaps out of the
        // caches: asked for a few pixels ahead, they arrive in time.
        constexpr int kPixelsAhead = 4;
        const int ahead_x = x + kPixelsAhead * down;
        if (ahead_x >= 0 && ahead_x < width) {
          const char* ahead = reinterpret_cast<const char*>(stored_row + static_cast<size_t>(ahead_x) * disparities);
          for (size_t byte = 0; byte < disparities * sizeof(std::uint16_t); byte += 64) __builtin_prefetch(ahead + byte);
        }
      }
      auto pathsOf = [&](int first_path) {
        TwoPaths paths{};
        for (int i = 0; i < 2; ++i) {
          const int p = first_path + i;
          paths.in[i] = from[p];
          paths.in_min[i] = from_minimum[p];
          paths.jump[i] = static_cast<std::int16_t>(from_minimum[p] + jump[p]);
          paths.out[i] = to[p];
        }
        return paths;
      };
      TwoPaths first_pair = pathsOf(0), second_pair = pathsOf(2);
      const auto penalty = static_cast<std::int16_t>(p1);
      constexpr PathSum kFirst = kSum == PathSum::kNone ? PathSum::kNone : PathSum::kStart;
      stepTwoPaths<kFirst>(cost, first_pair, penalty, disparities, partial_.data(), stored, total);
      stepTwoPaths<kSum>(cost, second_pair, penalty, disparities, partial_.data(), stored, total);
      for (int i = 0; i < 2; ++i) {
        *to_minimum[i] = first_pair.smallest[i];
        *to_minimum[2 + i] = second_pair.smallest[i];
      }
      std::swap(along_, along_next_);
    }
    std::swap(previous_, current_);
  }

 private:
  const SweepContext& context_;
  int down_, first_row_;
  std::vector<PathRows> previous_, current_;  // [path][x]: the previous row's values and the current row's
  const PathRows start_;      // zeros
  PathRows along_, along_next_;
  std::vector<std::uint16_t> partial_;  // the first paths' sum at the pixel
};

// The row of a sweep's k-th step.
int rowOfStep(const PathSweep& sweep, int k, int height) { return sweep.down() > 0 ? k : height - 1 - k; }

// With a workspace kept between pairs: the two sweeps meet. For its first
// `stored_rows` rows the sweep works out the matching costs into the
// shared cost volume and writes its paths' sums to the shared sum volume;
// on the rest, which the other sweep has already passed, it reads the
// costs the other kept, adds the other's sums to its own and chooses the
// row's winners at once, while the row is in the cache. `rows_done`
// counts the rows each has finished, down (0) and up (1).
struct SharedVolumes {
  std::uint16_t* sums;   // [y][x][d]: one sweep's four paths, for the other to add
  std::uint8_t* costs;   // [y][x][d]
  std::atomic<int> rows_done[2];
};
HULLMAP_VECTOR_CLONES
void sweepSharingVolumes(const SweepContext& context, SharedVolumes& volumes, const SweepOutput& output, int down,
                         int stored_rows) {
  const int width = context.width, height = context.height, disparities = context.disparities;
  const int me = down > 0 ? 0 : 1;
  PathSweep paths(context, down);
  std::vector<std::uint16_t> row_sums(static_cast<size_t>(width) * disparities);
  WinnerScratch winner_scratch;
  CostRowScratch cost_scratch;
  for (int k = 0; k < height; ++k) {
    const int y = rowOfStep(paths, k, height);
    const size_t row_offset = static_cast<size_t>(y) * width * disparities;
    std::uint8_t* row_costs = volumes.costs + row_offset;
    std::uint16_t* stored = volumes.sums + row_offset;
    if (k < stored_rows) {
      // Still in the cache when this sweep's paths read them.
      rowCosts(context.left_census, context.right_census, context.bends, context.first, disparities, y, cost_scratch,
               row_costs);
      paths.stepRow<PathSum::kStore>(y, row_costs, stored, nullptr);
    } else {
      // The other sweep must have written this row's sums and costs.
      const int other_rows_needed = down > 0 ? height - y : y + 1;
      while (volumes.rows_done[1 - me].load(std::memory_order_acquire) < other_rows_needed) std::this_thread::yield();
      paths.stepRow<PathSum::kTotal>(y, row_costs, stored, row_sums.data());
      chooseRowWinners(row_sums.data(), row_costs, width, context.first, disparities, context.options, winner_scratch,
                       output.row(y));
    }
    volumes.rows_done[me].store(k + 1, std::memory_order_release);
  }
}

// Without a workspace (one pair in a process, whose fresh pages the kernel
// must clear, a tenth of a millisecond to milliseconds per MB on a virtual
// machine): the sums of only a block of rows at a time. Each sweep first
// carries its paths over its own half of the image (the upper half going
// down), keeping its state every kBlockRows rows (a checkpoint). Then it
// goes on over the other half, block by block: the other sweep's paths
// over the block are worked out again from the other's checkpoint, their
// sums kept, and this sweep adds its own to them and chooses the winners.
// A sixth of the memory of the sum volume or less (about 67 MB at 1282
// x 1110 and 128 disparities, against 364 MB), for half as many path
// steps again; the same sums, so the same disparities.
constexpr int kBlockRows = 32;

// The rows of a sweep's own half: its first `ownRows` steps.
int ownRows(const PathSweep& sweep, int height) { return sweep.down() > 0 ? height / 2 : height - height / 2; }

// A sweep's states at the start of each block of its own half.
class Checkpoints {
 public:
  Checkpoints(const PathSweep& sweep, int height)
      : state_size_(sweep.stateSize()),
        states_(state_size_ * static_cast<size_t>((ownRows(sweep, height) + kBlockRows - 1) / kBlockRows)) {}
  std::int16_t* at(int block) { return states_.get() + block * state_size_; }
  const std::int16_t* at(int block) const { return states_.get() + block * state_size_; }

 private:
  size_t state_size_;
  LargeBuffer<std::int16_t> states_;
};

HULLMAP_VECTOR_CLONES
void sweepOwnHalf(const SweepContext& context, PathSweep& paths, Checkpoints& checkpoints) {
  std::vector<std::uint8_t> row_costs(static_cast<size_t>(context.width) * context.disparities);
  CostRowScratch cost_scratch;
  for (int k = 0; k < ownRows(paths, context.height); ++k) {
    if (k % kBlockRows == 0) paths.saveState(checkpoints.at(k / kBlockRows));
    const int y = rowOfStep(paths, k, context.height);
    rowCosts(context.left_census, context.right_census, context.bends, context.first, context.disparities, y,
             cost_scratch, row_costs.data());
    paths.stepRow<PathSum::kNone>(y, row_costs.data(), nullptr, nullptr);
  }
}

// `paths` as sweepOwnHalf left it; `other_checkpoints` those of the other
// direction's own half, which this one now crosses.
HULLMAP_VECTOR_CLONES
void sweepOtherHalf(const SweepContext& context, const SweepOutput& output, PathSweep& paths,
                    const Checkpoints& other_checkpoints) {
  const int width = context.width, height = context.height, disparities = context.disparities;
  const size_t row_voxels = static_cast<size_t>(width) * disparities;
  PathSweep other(context, -paths.down());
  const int other_rows = ownRows(other, height);
  LargeBuffer<std::uint8_t> block_costs(kBlockRows * row_voxels);
  LargeBuffer<std::uint16_t> block_sums(kBlockRows * row_voxels);
  std::vector<std::uint16_t> row_sums(row_voxels);
  CostRowScratch cost_scratch;
  WinnerScratch winner_scratch;
  // The other's blocks in this sweep's order: its last block first.
  for (int block = (other_rows - 1) / kBlockRows; block >= 0; --block) {
    const int begin = block * kBlockRows, end = std::min(begin + kBlockRows, other_rows);  // the other's steps
    other.restoreState(other_checkpoints.at(block));
    for (int k = begin; k < end; ++k) {
      const int y = rowOfStep(other, k, height);
      std::uint8_t* row_costs = &block_costs[(k - begin) * row_voxels];
      rowCosts(context.left_census, context.right_census, context.bends, context.first, disparities, y, cost_scratch,
               row_costs);
      other.stepRow<PathSum::kStore>(y, row_costs, &block_sums[(k - begin) * row_voxels], nullptr);
    }
    for (int k = end - 1; k >= begin; --k) {
      const int y = rowOfStep(other, k, height);
      const std::uint8_t* row_costs = &block_costs[(k - begin) * row_voxels];
      paths.stepRow<PathSum::kTotal>(y, row_costs, &block_sums[(k - begin) * row_voxels], row_sums.data());
      chooseRowWinners(row_sums.data(), row_costs, width, context.first, disparities, context.options, winner_scratch,
                       output.row(y));
    }
  }
}

}  // namespace

DisparityMap matchSemiGlobal(const cv::Mat& left, const cv::Mat& right, const BendTable* bends,
                             const SemiGlobalOptions& options, MatchingWorkspace* workspace) {
  const bool grey = left.type() == CV_8UC1 || left.type() == CV_16UC1;
  if (!grey || right.type() != left.type() || left.size() != right.size()) {
    throw InputError("semi-global matching: two 8 or 16-bit grey images of one size and type are needed");
  }
  if (options.min_disparity < 0 || options.disparities < 3) {
    throw InputError("semi-global matching: at least 3 disparities from a minimum of 0 or more");
  }
  if (bends && (bends->first != options.min_disparity || bends->disparities < options.disparities)) {
    throw InputError("semi-global matching: the bend table does not cover the disparities searched");
  }
  const int width = left.cols, height = left.rows, disparities = options.disparities;
  MatchingWorkspace own_workspace;  // for the census images; its volumes stay empty
  MatchingWorkspace::Buffers& buffers = (workspace ? *workspace : own_workspace).buffers();
  // Census bits of a flat, noisy patch flip with the noise; a slight blur
  // first steadies them (on the simulator's demo dive sigma 1 px doubles
  // the pixels that pass the checks, 7.7 % to 14.8 %, for a median error
  // of 2.1 mm instead of 1.7 mm at 0.6 m).
  // (Into the workspace's own images: blurred into a header of the input,
  // OpenCV would write over the caller's pixels.)
  const cv::Mat* left_census_input = &left;
  const cv::Mat* right_census_input = &right;
  if (options.prefilter_sigma_px > 0) {
    cv::GaussianBlur(left, buffers.left_smooth, cv::Size(0, 0), options.prefilter_sigma_px);
    cv::GaussianBlur(right, buffers.right_smooth, cv::Size(0, 0), options.prefilter_sigma_px);
    left_census_input = &buffers.left_smooth;
    right_census_input = &buffers.right_smooth;
  }
  censusTransform(*left_census_input, buffers.left_census, options.census_step_px);
  censusTransform(*right_census_input, buffers.right_census, options.census_step_px);
  const PaddedCensus right_census(buffers.right_census, buffers.padded_right_census);

  cv::Mat1f disparity(height, width, std::numeric_limits<float>::quiet_NaN());
  cv::Mat1f confidence(height, width, 0.0f);
  cv::Mat1s& disparity16 = buffers.disparity16;
  disparity16.create(height, width);
  disparity16.setTo(-16);
  const SweepContext context{buffers.left_census, right_census, bends, left, width, height, disparities,
                             options.min_disparity, options.p1 * kCostScale, options.p2 * kCostScale, options};
  const SweepOutput output{disparity, confidence, disparity16};
  if (workspace) {
    buffers.reserve(static_cast<size_t>(width) * height * disparities);
    SharedVolumes volumes{buffers.sums->get(), buffers.costs->get(), {}};
    volumes.rows_done[0] = volumes.rows_done[1] = 0;
#pragma omp parallel num_threads(2)
    {
      if (omp_get_num_threads() == 2) {
        // They meet in the middle: each stores the half it reaches first.
        if (omp_get_thread_num() == 0) {
          sweepSharingVolumes(context, volumes, output, +1, height / 2);
        } else {
          sweepSharingVolumes(context, volumes, output, -1, height - height / 2);
        }
      } else {  // one thread (inside another parallel region): all down, then all up
        sweepSharingVolumes(context, volumes, output, +1, height);
        sweepSharingVolumes(context, volumes, output, -1, 0);
      }
    }
  } else {
    PathSweep down(context, +1), up(context, -1);
    Checkpoints down_checkpoints(down, height), up_checkpoints(up, height);
#pragma omp parallel num_threads(2)
    {
      if (omp_get_num_threads() == 2) {
        const bool going_down = omp_get_thread_num() == 0;
        PathSweep& paths = going_down ? down : up;
        sweepOwnHalf(context, paths, going_down ? down_checkpoints : up_checkpoints);
#pragma omp barrier
        sweepOtherHalf(context, output, paths, going_down ? up_checkpoints : down_checkpoints);
      } else {  // one thread: both halves' first passes, then both second ones
        sweepOwnHalf(context, down, down_checkpoints);
        sweepOwnHalf(context, up, up_checkpoints);
        sweepOtherHalf(context, output, down, up_checkpoints);
        sweepOtherHalf(context, output, up, down_checkpoints);
      }
    }
  }
  // Islands of disparity too small to be surfaces.
  cv::filterSpeckles(disparity16, -16, options.speckle_px, options.speckle_step * 16);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (disparity16(y, x) < 0) {
        disparity(y, x) = std::numeric_limits<float>::quiet_NaN();
        confidence(y, x) = 0;
      }
    }
  }
  return {disparity, confidence};
}

}  // namespace hullmap
