// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cstdint>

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

inline bool any(LaneMask mask) {
  for (int k = 0; k < kLanes; ++k) {
    if (mask[k]) return true;
  }
  return false;
}

// std::min and std::max lane by lane, with their treatment of ties and NaN.
inline Lanes lanesMin(Lanes a, Lanes b) { return b < a ? b : a; }
inline Lanes lanesMax(Lanes a, Lanes b) { return a < b ? b : a; }

// A function of doubles applied lane by lane (std::sqrt, std::exp, ...).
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

// A vector per lane.
struct LaneVector3 {
  Lanes x, y, z;

  LaneVector3 operator+(const LaneVector3& other) const { return {x + other.x, y + other.y, z + other.z}; }
  LaneVector3 operator-(const LaneVector3& other) const { return {x - other.x, y - other.y, z - other.z}; }
  LaneVector3 operator*(Lanes factor) const { return {x * factor, y * factor, z * factor}; }
  Lanes dot(const LaneVector3& other) const { return x * other.x + y * other.y + z * other.z; }
};

}  // namespace hullmap
