// Nonlinear dynamic inversion (Eqs. 7, 10, 13) with one sign convention.
//
// Convention (errata 2-3): NED reference frame, z down. R (Eq. 2) maps the wind
// frame (x along the velocity, y to the right wing, z down in the plane of
// symmetry) to NED. Eq. (9) is authoritative: p'' = R (Gamma + b) + g,
// g = [0 0 g]. Lift acts along -z_w, tilted by the bank angle phi about x_w
// (positive phi: right wing down, lift towards +y_w), so
//   Gamma = [ (T-D)/m,  g n sin(phi),  -g n cos(phi) ]
// (Eq. 7 with the third component's sign taken from the lift direction).
// Level unaccelerated flight is Gamma = [0 0 -g]: n = 1, phi = 0.
#pragma once

#include "core/types.h"

namespace swarm::core {

struct AircraftInputs {
  double thrust_minus_drag_per_mass_mps2 = 0.0;  // (T - D) / m
  double load_factor = 1.0;                       // n = L / (m g), >= 0
  double bank_rad = 0.0;                          // phi in (-pi, pi]
};

Vec3 GammaFromInputs(const AircraftInputs& in);
// Inverse of GammaFromInputs. With n = 0 the bank angle is undefined; 0 is returned.
AircraftInputs InputsFromGamma(const Vec3& gamma);
// Eq. (13): Gamma = R^T (tau - g).
Vec3 GammaFromTau(const Mat3& r_wind_to_ned, const Vec3& tau_mps2);
// Eq. (10): tau = R Gamma + g.
Vec3 TauFromGamma(const Mat3& r_wind_to_ned, const Vec3& gamma);

inline AircraftInputs InputsFromTau(const Mat3& r, const Vec3& tau) {
  return InputsFromGamma(GammaFromTau(r, tau));
}
inline Vec3 TauFromInputs(const Mat3& r, const AircraftInputs& in) {
  return TauFromGamma(r, GammaFromInputs(in));
}

}  // namespace swarm::core
