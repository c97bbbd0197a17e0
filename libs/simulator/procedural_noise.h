// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <cstdint>

namespace hullmap {

// A 64-bit mix (the finaliser of SplitMix64): a hash of integers that the
// procedural textures and the sensor noise draw their randomness from, so
// that every value depends only on its position and seed, never on the
// order of evaluation. For a std::uint64_t, or for a vector of them (GCC's
// vector extensions) mixed lane by lane.
template <typename Words>
Words mix64Each(Words z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
inline std::uint64_t mix64(std::uint64_t z) { return mix64Each(z); }

// A uniform value in [0, 1) for the lattice point (i, j) of a layer `key`.
inline double latticeValue(std::int64_t i, std::int64_t j, std::uint64_t key) {
  const std::uint64_t h =
      mix64(key ^ mix64(static_cast<std::uint64_t>(i) * 0x100000001b3ULL ^ mix64(static_cast<std::uint64_t>(j))));
  return (h >> 11) * (1.0 / 9007199254740992.0);
}

// The draws of cell (i, j) of a layer of seeded features (a run of paint,
// a scratch): uniform values in [0, 1), one per index, so that each
// feature's size, place and kind depend only on its cell.
struct CellDraws {
  std::int64_t i, j;
  std::uint64_t key;
  double operator()(std::uint64_t index) const { return latticeValue(i, j, key + index); }
};

// Value noise in [0, 1]: lattice values `scale_m` apart, smoothly
// interpolated (smoothstep) between them.
inline double valueNoise(double x, double s, double scale_m, std::uint64_t key) {
  const double u = x / scale_m, v = s / scale_m;
  const double fi = std::floor(u), fj = std::floor(v);
  const auto i = static_cast<std::int64_t>(fi), j = static_cast<std::int64_t>(fj);
  auto smooth = [](double t) { return t * t * (3 - 2 * t); };
  const double fu = smooth(u - fi), fv = smooth(v - fj);
  const double a = latticeValue(i, j, key), b = latticeValue(i + 1, j, key);
  const double c = latticeValue(i, j + 1, key), d = latticeValue(i + 1, j + 1, key);
  return (1 - fv) * ((1 - fu) * a + fu * b) + fv * ((1 - fu) * c + fu * d);
}

}  // namespace hullmap
