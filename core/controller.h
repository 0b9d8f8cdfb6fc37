// Formation controllers behind one interface. Each is a pure step from
// explicit inputs and state to outputs and the next state, evaluated once per
// control period T and held (zero-order hold) in between (erratum 9).
#pragma once

#include <memory>
#include <string>

#include "core/errors.h"
#include "core/formation.h"
#include "core/types.h"

namespace swarm::core {

struct ControllerInput {
  Desired desired;      // p^d, p^d', p^d''
  ErrorTriple own;      // e, e', e''
  ErrorTriple coupled;  // e^c and derivatives
};

struct ControllerState {
  Vec3 tau_f_mps2 = Vec3::Zero();  // LPF state tau^f (Eq. 35); unused by the others
  Vec3 sta_v_mps2 = Vec3::Zero();  // super-twisting integral term v; unused by the others
};

// tau = tau_s + tau_f always. tau_f is the robust (switching) part as applied:
// the filtered signal for the LPF-SMC, u itself for the unfiltered and the
// saturated SMC, -k1 |s|^(1/2) sign(s) + v for super-twisting, zero for PD.
// u is the discontinuous signal: -eta sign(s) for the LPF-SMC and the SMC,
// -k2 sign(s) (the derivative of v) for super-twisting.
struct ControllerOutput {
  Vec3 s = Vec3::Zero();
  Vec3 tau_mps2 = Vec3::Zero();
  Vec3 tau_s_mps2 = Vec3::Zero();
  Vec3 tau_f_mps2 = Vec3::Zero();
  Vec3 u_mps2 = Vec3::Zero();
  ControllerState next;
};

enum class ControllerType { kLpfSmc, kSmc, kPd, kSatSmc, kSuperTwisting, kImplicitSuperTwisting };

std::string ControllerName(ControllerType type);               // "lpf_smc", ...

// Throws std::invalid_argument "CONTROLLER: WHAT must be finite and > 0, got
// VALUE" unless value is finite and > 0 (every controller's gains).
void RequirePositiveGain(const char* controller, const char* what, double value);
bool ParseControllerName(const std::string& name, ControllerType* type);

// Anti-windup by conditional integration (clamping; e.g. Visioli 2006,
// Practical PID Control, Sec. 3.4; docs/actuators.md): at a step whose
// output the actuators cut, tau + excess applied instead of tau, every
// component of the controller's state (the LPF's tau^f, the super-twisting
// integral v) that would move further in the direction that was cut is held
// at its value: next_l = state_l where (next_l - state_l) excess_l < 0. The
// rest of `next` is returned as it is. One rule for every controller:
// the state fields a controller does not use stay zero either way.
ControllerState ClampWindup(const ControllerState& state, const ControllerState& next, const Vec3& excess_mps2);

class Controller {
 public:
  virtual ~Controller() = default;
  virtual ControllerOutput Step(const ControllerState& state, const ControllerInput& in) const = 0;
};

// Proposed LPF-SMC, Eqs. (33)-(36). The filter (35) is discretised exactly for
// a piecewise-constant u over the control period T:
//   tau_f[k+1] = exp(-zeta T) tau_f[k] + (1 - exp(-zeta T)) / zeta * u[k],
// and tau_f[k] (the filter's value at the sample instant) is applied at step k.
class LpfSmc final : public Controller {
 public:
  LpfSmc(double kp, double kd, double eta, double zeta, double period_s);
  ControllerOutput Step(const ControllerState& state, const ControllerInput& in) const override;

 private:
  double kp_, kd_, eta_, decay_, gain_;
};

// Baseline of Section 4 (erratum 10): s = e^c' + lambda e^c,
// tau = p^d'' - lambda e' - eta sign(s), unfiltered.
class Smc final : public Controller {
 public:
  Smc(double slope, double eta);
  ControllerOutput Step(const ControllerState& state, const ControllerInput& in) const override;

 private:
  double slope_, eta_;
};

// Boundary-layer SMC: as Smc with sign(s) replaced by sat(s / boundary_layer).
class SatSmc final : public Controller {
 public:
  SatSmc(double slope, double eta, double boundary_layer);
  ControllerOutput Step(const ControllerState& state, const ControllerInput& in) const override;

 private:
  double slope_, eta_, boundary_layer_;
};

// PD: tau^s of Eq. (34) alone (no robust term); s of Eq. (31) is reported.
class Pd final : public Controller {
 public:
  Pd(double kp, double kd);
  ControllerOutput Step(const ControllerState& state, const ControllerInput& in) const override;

 private:
  double kp_, kd_;
};

}  // namespace swarm::core
