// Actuator limits (beyond the paper, whose actuators are ideal): bounds and
// rate limits on the aircraft inputs of Eq. (5), (T-D)/m, n and phi, applied
// once per control period to the inputs the dynamic inversion asks for
// (docs/actuators.md).
//
// The bounds: (T-D)/m in [min, max]; n in [n_min, n_max] with 0 <= n_min
// (lift is never negative in the convention of nldi.h); |phi| <= bank_max
// <= pi/2. n and phi are not clamped one by one: the lift per mass
// g n (sin phi, cos phi) (right, up in the plane normal to the velocity)
// is projected on the feasible annular sector, i.e. the nearest lift the
// vehicle can make. Clamping phi alone would keep lift up when the command
// asks to push down (|phi| > pi/2). Then each input moves at most
// rate * T from the value applied over the previous period.
//
// Pure functions of explicit inputs: the agent's controller limits its own
// command (and unwinds its state, Controller::Unwind) and the plant limits
// what it flies, both with this one function; with the agent's command
// already within the limits, the plant's limiting leaves it unchanged.
#pragma once

#include <cstdint>

#include "core/nldi.h"

namespace swarm::core {

struct ActuatorLimits {
  bool enabled = false;  // false: ideal actuators (the paper); nothing is limited
  double thrust_minus_drag_min_mps2 = -3.0, thrust_minus_drag_max_mps2 = 5.0;
  double load_factor_min = 0.0, load_factor_max = 3.5;
  double bank_max_rad = 0.78539816339744831;  // 45 deg
  // Rates (per second); +inf: no rate limit.
  double thrust_minus_drag_rate_mps3 = 10.0;
  double load_factor_rate_per_s = 2.0;
  double bank_rate_radps = 1.0471975511965976;  // 60 deg/s
  bool anti_windup = true;  // the controller's state follows the applied input (Controller::Unwind)
};

// Which limits were active: bits of Saturation.
enum SaturationBit : uint32_t {
  kThrustBound = 1u << 0,
  kLoadFactorBound = 1u << 1,
  kBankBound = 1u << 2,
  kThrustRate = 1u << 3,
  kLoadFactorRate = 1u << 4,
  kBankRate = 1u << 5,
};

struct LimitedInputs {
  AircraftInputs applied;
  uint32_t saturated = 0;  // SaturationBit mask; 0: applied == commanded, bit for bit
};

// The inputs flown for `commanded` when `previous` was applied over the
// last control period of `period_s`. With limits disabled, `commanded`
// itself. `previous` is assumed within the bounds (what a limiter applied,
// or trim).
LimitedInputs LimitInputs(const ActuatorLimits& limits, const AircraftInputs& commanded,
                          const AircraftInputs& previous, double period_s);

// Whether `in` lies within the bounds (not the rates), within `slack`.
bool WithinBounds(const ActuatorLimits& limits, const AircraftInputs& in, double slack = 0.0);

}  // namespace swarm::core
