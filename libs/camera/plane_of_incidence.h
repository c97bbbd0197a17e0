// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <vector>

#include "camera/scalar.h"

namespace hullmap {

// Forward projection through a flat port, reduced to one unknown.
//
// The ray from the centre of projection to a point P in water stays in the
// plane spanned by the port normal n and P (the plane of incidence). In that
// plane it is fixed by its slope in air, tau = tan(theta_air), the angle
// measured from n. Snell's law, n_air sin(theta_air) = n_i sin(theta_i),
// gives the slope in each further layer i as
//     g_i(tau) = n_air tau / sqrt(n_i^2 + (n_i^2 - n_air^2) tau^2),
// so the ray's distance from the port axis after the three layers is
//     r(tau) = d tau + t g_port(tau) + h g_water(tau),
// with d the distance to the inner surface, t the thickness and h the depth
// of P beyond the outer surface. P's own distance from the axis is rho, so
// the projection solves r(tau) = rho. Every term increases with tau, so the
// root is unique, and a safeguarded cubic (Chebyshev) iteration finds it.
// This is the plane-of-incidence formulation of Agrawal et al., CVPR 2012,
// solved iteratively instead of through their 12th-degree polynomial; the
// unknown is the air slope so that the lens needs no further square root.
struct PortLayers {
  double distance = 0;   // d: centre of projection to inner surface, metres
  double thickness = 0;  // t
  double air = 1, port = 1, water = 1;  // absolute refractive indices

  // The supremum of tau: infinite unless a layer's index is below the air's,
  // where rays steeper than its critical angle are totally reflected.
  double maxAirSlope() const {
    double limit = std::numeric_limits<double>::infinity();
    for (double n : {port, water}) {
      if (n < air) limit = std::min(limit, n / std::sqrt(air * air - n * n));
    }
    return limit;
  }
};

// Slope in layer `n` of a ray with slope `tau` in air, for any scalar type.
template <typename T>
T layerSlope(const T& tau, const T& n_air, const T& n) {
  using std::sqrt;
  return n_air * tau / sqrt(n * n + (n * n - n_air * n_air) * tau * tau);
}

// r(tau), for any scalar type (Ceres jets included).
template <typename T>
T radialOffset(const T& tau, const T& d, const T& t, const T& h, const T& n_air,
               const T& n_port, const T& n_water) {
  return d * tau + t * layerSlope(tau, n_air, n_port) + h * layerSlope(tau, n_air, n_water);
}

// dr/dtau, for any scalar type: d g_i / d tau = n_air n_i^2 / root_i^3.
template <typename T>
T radialOffsetSlope(const T& tau, const T& d, const T& t, const T& h, const T& n_air,
                    const T& n_port, const T& n_water) {
  using std::sqrt;
  auto derivative = [&](const T& n) {
    const T w = n * n + (n * n - n_air * n_air) * tau * tau;
    return n_air * n * n / (w * sqrt(w));
  };
  return d + t * derivative(n_port) + h * derivative(n_water);
}

// One step of Chebyshev's cubic method for r(tau) = rho, written with a
// single division. With root_i = sqrt(n_i^2 + c_i tau^2), c_i = n_i^2 - n_air^2,
// and P = root_port root_water:
//   f   = r - rho = E / P,   E = d tau P + n_air tau (t root_water + h root_port) - rho P
//   f'  = N3 / P^3,          N3 = d P^3 + n_air (t n_port^2 root_water^3 + h n_water^2 root_port^3)
//   f'' = N5 / P^5,          N5 = -3 n_air tau (t n_port^2 c_port root_water^5 + h n_water^2 c_water root_port^5)
// Newton's step is f / f' = E P^2 / N3 and Chebyshev's
// f/f' (1 + f/f' f''/(2 f')) = newton (1 + E N5 / (2 N3^2)).
struct ChebyshevStep {
  double residual;         // E: the sign of f(tau)
  double newton;           // f / f'
  double chebyshev;        // the cubic step
  double curvature_scale;  // |f''| / f', the inverse length over which f bends
};

inline ChebyshevStep chebyshevStep(const PortLayers& layers, double rho, double h, double tau) {
  const double tau2 = tau * tau;
  const double n2_air = layers.air * layers.air;
  const double n2_port = layers.port * layers.port;
  const double n2_water = layers.water * layers.water;
  const double c_port = n2_port - n2_air, c_water = n2_water - n2_air;
  const double root_port = std::sqrt(n2_port + c_port * tau2);
  const double root_water = std::sqrt(n2_water + c_water * tau2);
  const double product = root_port * root_water;
  const double product2 = product * product;
  const double port_term = layers.thickness * n2_port * root_water * root_water * root_water;
  const double water_term = h * n2_water * root_port * root_port * root_port;
  const double e = tau * (layers.distance * product +
                          layers.air * (layers.thickness * root_water + h * root_port)) -
                   rho * product;
  const double n3 = layers.distance * product2 * product + layers.air * (port_term + water_term);
  const double n5 = -3.0 * layers.air * tau *
                    (port_term * c_port * root_water * root_water +
                     water_term * c_water * root_port * root_port);
  const double inverse_n3 = 1.0 / n3;
  const double newton = e * product2 * inverse_n3;
  return {e, newton, newton + 0.5 * newton * e * n5 * inverse_n3 * inverse_n3,
          std::abs(n5) * inverse_n3 / product2};
}

struct AirSlopeSolution {
  double air_slope = 0;  // tau
  int iterations = 0;
};

// The tau with r(tau) = rho, to about 1e-15 relative, starting from
// `initial_guess` (any value; a good one saves iterations). Requires
// rho >= 0 and h >= 0.
inline AirSlopeSolution solveAirSlope(const PortLayers& layers, double rho, double h,
                                      double initial_guess) {
  if (!(rho > 0)) return {0.0, 0};
  // The root lies in (lo, hi): r(0) - rho < 0, and r grows without bound
  // towards the largest slope.
  double lo = 0.0, hi = layers.maxAirSlope();
  double tau = (initial_guess > lo && initial_guess < hi) ? initial_guess
               : std::isfinite(hi)                         ? 0.5 * hi
                                                           : rho / (h + layers.distance + layers.thickness);
  constexpr int kMaxIterations = 200;
  for (int iteration = 1; iteration <= kMaxIterations; ++iteration) {
    const ChebyshevStep step = chebyshevStep(layers, rho, h, tau);
    if (step.residual == 0) return {tau, iteration};
    (step.residual < 0 ? lo : hi) = tau;

    // Newton's step estimates the distance to the root. Far from it (the
    // step long against the curvature scale) the cubic correction factor
    // 1 + newton f''/(2 f') means nothing and can even vanish, so Newton's
    // step is taken; near it the cubic step is. After a cubic step the error
    // is about K newton^3, with K of order (f''/f')^2 or 1, whichever is
    // larger: a Newton step small both against tau and against the curvature
    // scale leaves below 1e-15 of tau.
    const double newton_length = std::abs(step.newton);
    const double bend = newton_length * step.curvature_scale;
    double next = tau - (bend < 0.5 ? step.chebyshev : step.newton);
    if (newton_length <= 1e-5 * tau && bend <= 1e-5) return {next, iteration};
    if (!(next > lo && next < hi)) {  // bisection (or growth) as the last safeguard
      next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2 * lo + 1;
    }
    if (std::abs(next - tau) <= 1e-16 * tau || hi - lo <= 1e-16 * lo) return {next, iteration};
    tau = next;
  }
  return {tau, kMaxIterations};
}

// A first guess for tau good to about 1e-6 relative, so that one cubic step
// usually finishes the solve. With slope = rho / z (the direction of P from
// the port axis) and s = (d + t) / z (its inverse axial distance), tau is an
// odd function of the slope, so tau / slope is a smooth function of slope^2:
// that ratio is tabulated over (slope^2, s) and looked up without waiting
// for the square root of rho^2. The table depends on d, t and the indices,
// never on the port's tilt. It also holds the largest tau whose ray still
// leaves the port inside its clear aperture (the exit radius grows with tau).
class AirSlopeTable {
 public:
  AirSlopeTable() = default;
  AirSlopeTable(const PortLayers& layers, double aperture_diameter);

  double maxAirSlopeInAperture() const { return max_slope_in_aperture_; }

  // rho: distance of P from the port axis, z > d + t: its coordinate along the axis.
  double initialGuess(double rho, double rho2, double z) const {
    const double inverse_z = 1.0 / z;
    const double u = rho2 * inverse_z * inverse_z * kScaleSlope2;
    const double s = port_depth_ * inverse_z * kScaleS;
    if (!(u < kNodesSlope2 - 1) || !(s < kNodesS - 1)) {
      return straightWaterRayGuess(layers_, rho * inverse_z);
    }
    const int i_u = static_cast<int>(u);
    const int i_s = static_cast<int>(s);
    const double w_u = u - i_u, w_s = s - i_s;
    const float* row0 = &ratios_[i_s * kNodesSlope2 + i_u];
    const float* row1 = row0 + kNodesSlope2;
    const double ratio = (1 - w_s) * ((1 - w_u) * row0[0] + w_u * row0[1]) +
                         w_s * ((1 - w_u) * row1[0] + w_u * row1[1]);
    return ratio * rho * inverse_z;
  }

  // The air slope of a point infinitely far along `slope`, where the port's
  // offsets vanish: tau with g_water(tau) = slope, capped at air rays 89.9
  // degrees from the normal where the slope is past the critical angle.
  static double straightWaterRayGuess(const PortLayers& layers, double slope) {
    constexpr double kMaxGuess = 573.0;  // tan(89.9 degrees)
    const double denominator =
        layers.air * layers.air - (layers.water * layers.water - layers.air * layers.air) * slope * slope;
    if (!(denominator > 0)) return kMaxGuess;
    return std::min(kMaxGuess, slope * layers.water / std::sqrt(denominator));
  }

 private:
  static constexpr int kNodesSlope2 = 513;
  static constexpr int kNodesS = 129;
  static constexpr double kMaxSlope2 = 2.25;  // slope up to 1.5, 56 degrees
  static constexpr double kScaleSlope2 = (kNodesSlope2 - 1) / kMaxSlope2;
  static constexpr double kScaleS = kNodesS - 1;

  PortLayers layers_;
  double port_depth_ = 0;
  double max_slope_in_aperture_ = 0;
  std::vector<float> ratios_;  // tau / slope at (s_i, slope2_j), row-major in s
};

// Where a ray with air slope tau leaves the port: its distance from the
// axis on the outer surface.
inline double exitRadius(const PortLayers& layers, double tau) {
  return layers.distance * tau + layers.thickness * layerSlope(tau, layers.air, layers.port);
}

// The direction in air (camera frame, not normalised) of the ray that reaches
// `point` (camera frame, in water) through the port, for any scalar type.
// port: unit normal (3), distance, thickness; a calibration that moves the
// normal keeps it unit with ceres::SphereManifold<3>. indices: air, port, water.
// Returns false when no such ray exists or it misses the aperture.
// `table` may be null (for example while a calibration moves the port).
//
// For jets, tau is solved on plain values and then refined by one Newton step
// evaluated in jets: at the root that step changes no value but carries
// dtau/dparameters = -(dr/dparameters) / (dr/dtau), the implicit function theorem.
template <typename T>
bool airDirectionThroughPort(const T* point, const T* port, const T* indices,
                             double aperture_diameter, const AirSlopeTable* table,
                             T* air_direction) {
  using std::sqrt;
  const T* n = port;
  const T& d = port[3];
  const T& t = port[4];
  const T z = n[0] * point[0] + n[1] * point[1] + n[2] * point[2];
  const T h = z - d - t;
  if (!(h > T(0))) return false;  // the point is not in the water

  const T radial[3] = {point[0] - z * n[0], point[1] - z * n[1], point[2] - z * n[2]};
  const T rho2 = radial[0] * radial[0] + radial[1] * radial[1] + radial[2] * radial[2];

  const PortLayers layers{scalarPart(d), scalarPart(t), scalarPart(indices[0]),
                          scalarPart(indices[1]), scalarPart(indices[2])};
  const double rho_value = std::sqrt(scalarPart(rho2));
  const double z_value = scalarPart(z);
  if constexpr (std::is_same_v<T, double>) {
    // Every index the same (a camera in air): the ray runs straight from
    // the lens centre, tau = rho / z, and the direction is the point's.
    // (Jets keep the general solve: their derivatives with respect to the
    // indices are not those of a straight ray.)
    if (layers.air == layers.port && layers.port == layers.water) {
      const double exit_radius = (layers.distance + layers.thickness) * rho_value / z_value;
      if (!(exit_radius <= 0.5 * aperture_diameter)) return false;
      for (int i = 0; i < 3; ++i) air_direction[i] = point[i];
      return true;
    }
  }
  double tau_value;
  if (table != nullptr) {
    tau_value = solveAirSlope(layers, rho_value, scalarPart(h),
                              table->initialGuess(rho_value, scalarPart(rho2), z_value))
                    .air_slope;
    if (!(tau_value <= table->maxAirSlopeInAperture())) return false;
  } else {
    tau_value = solveAirSlope(layers, rho_value, scalarPart(h),
                              AirSlopeTable::straightWaterRayGuess(layers, rho_value / z_value))
                    .air_slope;
    if (!(exitRadius(layers, tau_value) <= 0.5 * aperture_diameter)) return false;
  }

  if (!(rho_value > 1e-300)) {
    // On the port axis the ray runs along the normal. Near it tau grows as
    // rho / r'(0), so radial / r'(0) + n has the value n and the right
    // derivatives with respect to the point.
    const T slope_at_axis = d + t * indices[0] / indices[1] + h * indices[0] / indices[2];
    for (int i = 0; i < 3; ++i) air_direction[i] = radial[i] / slope_at_axis + n[i];
    return true;
  }
  T rho, tau = T(tau_value);
  if constexpr (std::is_same_v<T, double>) {
    rho = rho_value;
  } else {
    rho = sqrt(rho2);
    tau = tau - (radialOffset(tau, d, t, h, indices[0], indices[1], indices[2]) - rho) /
                    radialOffsetSlope(tau, d, t, h, indices[0], indices[1], indices[2]);
  }
  // A step rho along the normal and tau rho across it (along radial, whose
  // length is rho): the slope is tau, and no division lengthens the chain.
  for (int i = 0; i < 3; ++i) air_direction[i] = tau * radial[i] + rho * n[i];
  return true;
}

}  // namespace hullmap
