// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <cmath>
#include <random>
#include <vector>

namespace hullmap::testing_support {

// A smooth random texture for stereo tests: a sum of 60 sinusoids of
// random frequency, direction and phase about mid grey, with `contrast`
// its standard deviation in grey levels. Sampled exactly at any point, so
// that a shifted image needs no interpolation.
class SinusoidTexture {
 public:
  SinusoidTexture(unsigned seed, double contrast) : contrast_(contrast) {
    std::mt19937 random(seed);
    std::uniform_real_distribution<double> frequency(0.05, 0.9), phase(0, 2 * M_PI), direction(0, M_PI);
    for (int k = 0; k < 60; ++k) {
      const double f = frequency(random), a = direction(random);
      waves_.push_back({f * std::cos(a), f * std::sin(a), phase(random)});
    }
  }
  double operator()(double x, double y) const {
    double value = 0;
    for (const Wave& w : waves_) value += std::sin(w.fx * x + w.fy * y + w.phase);
    return 128 + contrast_ * value / std::sqrt(0.5 * waves_.size());  // each sinusoid's variance is 1/2
  }

 private:
  struct Wave {
    double fx, fy, phase;
  };
  double contrast_;
  std::vector<Wave> waves_;
};

}  // namespace hullmap::testing_support
