// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace hullmap {

// Doubles computed side by side, for tracing several rays at once: as many
// as one SIMD register of the target holds (eight with AVX-512, four with
// AVX, two on plain x86-64). These are GCC's vector extensions, and the
// arithmetic is the same IEEE arithmetic as on scalars, lane by lane, so
// that a lane gives what the scalar code gives.
#if defined(__AVX512F__)
inline constexpr int kLanes = 8;
#elif defined(__AVX__)
inline constexpr int kLanes = 4;
#else
inline constexpr int kLanes = 2;
#endif
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));
// Integers per lane, and the result of comparing Lanes: all ones where true.
using LaneIntegers = std::int64_t __attribute__((vector_size(kLanes * sizeof(std::int64_t))));
using LaneMask = LaneIntegers;

inline Lanes broadcast(double value) { return Lanes{} + value; }
inline LaneMask maskOf(bool value) { return LaneMask{} - static_cast<std::int64_t>(value); }

#if defined(__AVX512F__) && defined(__AVX512DQ__)
// A mask as AVX-512 takes it, a bit per lane (each lane's sign bit).
inline __mmask8 maskBits(LaneMask mask) { return _mm512_movepi64_mask(reinterpret_cast<__m512i>(mask)); }
#endif

// Whether any lane of a mask is set. The loop over the lanes is what GCC
// would make of it, a lane at a time; the instruction that tests a whole
// register takes one step (masks are all ones or all zeros per lane, so
// their sign bits tell).
inline bool any(LaneMask mask) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
  return maskBits(mask) != 0;
#elif defined(__AVX__)
  return !_mm256_testz_si256(reinterpret_cast<__m256i>(mask), reinterpret_cast<__m256i>(mask));
#elif defined(__SSE2__)
  return _mm_movemask_pd(reinterpret_cast<__m128d>(mask)) != 0;
#else
  for (int k = 0; k < kLanes; ++k) {
    if (mask[k]) return true;
  }
  return false;
#endif
}

// std::min and std::max lane by lane, with their treatment of ties and NaN.
inline Lanes lanesMin(Lanes a, Lanes b) { return b < a ? b : a; }
inline Lanes lanesMax(Lanes a, Lanes b) { return a < b ? b : a; }

// A function of doubles applied lane by lane.
template <typename Function>
Lanes eachLane(Lanes values, Function function) {
  for (int k = 0; k < kLanes; ++k) values[k] = function(values[k]);
  return values;
}

template <typename Function>
Lanes eachLane(Lanes first, Lanes second, Function function) {
  for (int k = 0; k < kLanes; ++k) first[k] = function(first[k], second[k]);
  return first;
}

// The square root lane by lane.
inline Lanes sqrtLanes(Lanes values) {
  return eachLane(values, [](double value) { return std::sqrt(value); });
}

// floor() lane by lane, for |w| below 2^31: through conversions to 32-bit
// integers, which every x86-64 target does a register at a time (GCC turns
// a lane-by-lane std::floor into slower code).
inline Lanes floorLanes(Lanes w) {
  using Int32Lanes = std::int32_t __attribute__((vector_size(kLanes * sizeof(std::int32_t))));
  const Lanes truncated = __builtin_convertvector(__builtin_convertvector(w, Int32Lanes), Lanes);
  return truncated > w ? truncated - 1 : truncated;
}

// The float at each lane's address (an integer), widened to double, in the
// lanes of `mask`; zero in the others, whose addresses are not read. One
// gather instruction with AVX-512, a load per lane otherwise.
inline Lanes gatherFloats(LaneIntegers addresses, LaneMask mask) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
  const __mmask8 lanes = maskBits(mask);
  const __m256 floats = _mm512_mask_i64gather_ps(_mm256_setzero_ps(), lanes, reinterpret_cast<__m512i>(addresses),
                                                 nullptr, 1);
  using Floats = float __attribute__((vector_size(kLanes * sizeof(float))));
  return __builtin_convertvector(reinterpret_cast<Floats>(floats), Lanes);
#else
  Lanes values{};
  for (int k = 0; k < kLanes; ++k) {
    if (mask[k]) values[k] = *reinterpret_cast<const float*>(addresses[k]);
  }
  return values;
#endif
}

// The two floats at each lane's address, as gatherFloats gives one.
inline void gatherFloatPairs(LaneIntegers addresses, LaneMask mask, Lanes& first, Lanes& second) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
  const __mmask8 lanes = maskBits(mask);
  const __m512d pairs = _mm512_mask_i64gather_pd(_mm512_setzero_pd(), lanes, reinterpret_cast<__m512i>(addresses),
                                                 nullptr, 1);
  static_assert(kLanes == 8, "the shuffles below take eight pairs");
  using Floats = float __attribute__((vector_size(2 * kLanes * sizeof(float))));
  const Floats floats = reinterpret_cast<Floats>(pairs);
  first = __builtin_convertvector(__builtin_shufflevector(floats, floats, 0, 2, 4, 6, 8, 10, 12, 14), Lanes);
  second = __builtin_convertvector(__builtin_shufflevector(floats, floats, 1, 3, 5, 7, 9, 11, 13, 15), Lanes);
#else
  first = gatherFloats(addresses, mask);
  second = gatherFloats(addresses + static_cast<std::int64_t>(sizeof(float)), mask);
#endif
}

// The eight bytes at each lane's address, as one 64-bit integer (0 in the
// lanes not in `mask`).
inline LaneIntegers gatherWords(LaneIntegers addresses, LaneMask mask) {
#if defined(__AVX512F__) && defined(__AVX512DQ__)
  const __mmask8 lanes = maskBits(mask);
  return reinterpret_cast<LaneIntegers>(_mm512_mask_i64gather_epi64(
      _mm512_setzero_si512(), lanes, reinterpret_cast<__m512i>(addresses), nullptr, 1));
#else
  LaneIntegers words{};
  for (int k = 0; k < kLanes; ++k) {
    if (mask[k]) std::memcpy(&words[k], reinterpret_cast<const void*>(addresses[k]), sizeof(std::int64_t));
  }
  return words;
#endif
}

// ln 2 split into a part with trailing zeros, so that n times it is exact
// for the exponents of doubles, and the rest (the split of fdlibm's e_exp.c).
inline constexpr double kLn2High = 6.93147180369123816490e-01, kLn2Low = 1.90821492927058770002e-10;

// The polynomial c[0] x^(N-1) + c[1] x^(N-2) + ... + c[N-1], lane by lane,
// by Horner's rule. The series below pass their coefficients as constants
// (1 / n! written out): a loop over the factorials that divided at run time
// spent a scalar division per term, longer than the whole series.
template <std::size_t N>
Lanes horner(Lanes x, const double (&coefficients)[N]) {
  Lanes sum = broadcast(coefficients[0]);
  for (std::size_t k = 1; k < N; ++k) sum = sum * x + coefficients[k];
  return sum;
}

// exp() lane by lane in vector arithmetic, to within two units in the last
// place for arguments of -708 to 709 (clamped to them, so far smaller ones
// give about 3e-308 and larger ones about 8e307). Cody & Waite's method
// ("Software Manual for the Elementary Functions", 1980): x = n ln2 + r
// with |r| <= ln2 / 2 (ln 2 split as kLn2High + kLn2Low), e^r from its
// Taylor series (the terms past r^13 are below 1e-17 of it), and 2^n put
// straight into the exponent bits.
inline Lanes expLanes(Lanes x) {
  constexpr double kLog2E = 1.44269504088896338700;
  x = lanesMin(lanesMax(x, broadcast(-708.0)), broadcast(709.0));
  const Lanes n = floorLanes(x * kLog2E + 0.5);
  const Lanes r = (x - n * kLn2High) - n * kLn2Low;
  static constexpr double kInverseFactorials[] = {  // 1/13! down to 1/0!
      1 / 6227020800.0, 1 / 479001600.0, 1 / 39916800.0, 1 / 3628800.0, 1 / 362880.0, 1 / 40320.0, 1 / 5040.0,
      1 / 720.0,        1 / 120.0,       1 / 24.0,       1 / 6.0,       1 / 2.0,      1.0,         1.0};
  const LaneIntegers exponent = (__builtin_convertvector(n, LaneIntegers) + 1023) << 52;
  return horner(r, kInverseFactorials) * reinterpret_cast<Lanes>(exponent);
}

// log() lane by lane for positive normal numbers, to within a few units in
// the last place. x = 2^e m with m in [sqrt(1/2), sqrt(2)), and
// log m = 2 atanh(s) with s = (m - 1) / (m + 1), |s| < 0.172, from the
// series 2 (s + s^3/3 + s^5/5 + ...) (the terms past s^23 are below 1e-17
// of the sum); e ln 2 with ln 2 split as kLn2High + kLn2Low.
inline Lanes logLanes(Lanes x) {
  const LaneIntegers bits = reinterpret_cast<LaneIntegers>(x);
  const LaneIntegers biased_exponent = (bits >> 52) & 0x7ff;
  Lanes m = reinterpret_cast<Lanes>((bits & 0x000fffffffffffff) | (std::int64_t{1023} << 52));  // in [1, 2)
  const LaneMask halved = m > M_SQRT2;
  m = halved ? m * 0.5 : m;
  const Lanes e = __builtin_convertvector(biased_exponent - 1023 - halved, Lanes);  // a true mask is -1
  const Lanes s = (m - 1) / (m + 1), z = s * s;
  static constexpr double kInverseOdds[] = {1 / 23.0, 1 / 21.0, 1 / 19.0, 1 / 17.0, 1 / 15.0, 1 / 13.0,
                                            1 / 11.0, 1 / 9.0,  1 / 7.0,  1 / 5.0,  1 / 3.0,  1.0};
  return e * kLn2High + (e * kLn2Low + 2 * s * horner(z, kInverseOdds));
}

// sin and cos lane by lane, for |x| up to a few hundred, to within a few
// units in the last place of 1. x = n pi/2 + r with |r| <= pi/4 (pi/2 split
// as in fdlibm's k_rem_pio2: n times its first part is exact), sin r and
// cos r from their Taylor series (the terms past r^17 and r^18 are below
// 1e-19), and the quadrant n mod 4 picks which, with which sign.
inline void sinCosLanes(Lanes x, Lanes& sine, Lanes& cosine) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01, kPiOver2High = 1.57079632673412561417e+00,
                   kPiOver2Low = 6.07710050650619224932e-11;
  const Lanes n = floorLanes(x * kTwoOverPi + 0.5);
  const Lanes r = (x - n * kPiOver2High) - n * kPiOver2Low, r2 = r * r;
  // (-1)^k / (2k+1)! and (-1)^k / (2k)!, from the highest k down.
  static constexpr double kSinCoefficients[] = {1 / 355687428096000.0, -1 / 1307674368000.0, 1 / 6227020800.0,
                                                -1 / 39916800.0,       1 / 362880.0,         -1 / 5040.0,
                                                1 / 120.0,             -1 / 6.0,             1.0};
  static constexpr double kCosCoefficients[] = {-1 / 6402373705728000.0, 1 / 20922789888000.0, -1 / 87178291200.0,
                                                1 / 479001600.0,         -1 / 3628800.0,       1 / 40320.0,
                                                -1 / 720.0,              1 / 24.0,             -1 / 2.0,
                                                1.0};
  const Lanes sin_r = r * horner(r2, kSinCoefficients), cos_series = horner(r2, kCosCoefficients);
  const LaneIntegers quadrant = __builtin_convertvector(n, LaneIntegers) & 3;
  const LaneMask swapped = (quadrant & 1) != 0;
  sine = swapped ? cos_series : sin_r;
  cosine = swapped ? sin_r : cos_series;
  sine = (quadrant & 2) != 0 ? -sine : sine;
  cosine = ((quadrant + 1) & 2) != 0 ? -cosine : cosine;
}

// A vector per lane.
struct LaneVector3 {
  Lanes x, y, z;

  LaneVector3 operator+(const LaneVector3& other) const { return {x + other.x, y + other.y, z + other.z}; }
  LaneVector3 operator-(const LaneVector3& other) const { return {x - other.x, y - other.y, z - other.z}; }
  LaneVector3 operator*(Lanes factor) const { return {x * factor, y * factor, z * factor}; }
  Lanes dot(const LaneVector3& other) const { return x * other.x + y * other.y + z * other.z; }
};

}  // namespace hullmap
