#include "core/controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarm::core {
namespace {

void RequirePositive(const char* what, double value) { RequirePositiveGain("controller", what, value); }

// Eq. (34): tau^s = p^d'' - k_d e' - k_p e.
Vec3 SmoothTerm(const ControllerInput& in, double kp, double kd) {
  return in.desired.a_mps2 - kd * in.own.e_dot - kp * in.own.e;
}

}  // namespace

void RequirePositiveGain(const char* controller, const char* what, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(controller) + ": " + what + " must be finite and > 0, got " +
                                std::to_string(value));
  }
}

std::string ControllerName(ControllerType type) {
  switch (type) {
    case ControllerType::kLpfSmc: return "lpf_smc";
    case ControllerType::kSmc: return "smc";
    case ControllerType::kPd: return "pd";
    case ControllerType::kSatSmc: return "sat_smc";
    case ControllerType::kSuperTwisting: return "super_twisting";
    case ControllerType::kImplicitSuperTwisting: return "implicit_super_twisting";
  }
  return "unknown";
}

bool ParseControllerName(const std::string& name, ControllerType* type) {
  for (ControllerType t : {ControllerType::kLpfSmc, ControllerType::kSmc, ControllerType::kPd,
                           ControllerType::kSatSmc, ControllerType::kSuperTwisting,
                           ControllerType::kImplicitSuperTwisting}) {
    if (ControllerName(t) == name) {
      *type = t;
      return true;
    }
  }
  return false;
}

LpfSmc::LpfSmc(double kp, double kd, double eta, double zeta, double period_s)
    : kp_(kp), kd_(kd), eta_(eta) {
  RequirePositive("kp", kp);
  RequirePositive("kd", kd);
  RequirePositive("eta", eta);
  RequirePositive("zeta", zeta);
  RequirePositive("control period", period_s);
  decay_ = std::exp(-zeta * period_s);
  gain_ = -std::expm1(-zeta * period_s) / zeta;  // (1 - e^{-zeta T}) / zeta
}

ControllerState ClampWindup(const ControllerState& state, const ControllerState& next, const Vec3& excess_mps2) {
  ControllerState r = next;
  for (int l = 0; l < 3; ++l) {
    if ((next.tau_f_mps2[l] - state.tau_f_mps2[l]) * excess_mps2[l] < 0.0) r.tau_f_mps2[l] = state.tau_f_mps2[l];
    if ((next.sta_v_mps2[l] - state.sta_v_mps2[l]) * excess_mps2[l] < 0.0) r.sta_v_mps2[l] = state.sta_v_mps2[l];
  }
  return r;
}

ControllerOutput LpfSmc::Step(const ControllerState& state, const ControllerInput& in) const {
  ControllerOutput out;
  out.s = SecondOrderSurface(in.coupled, kp_, kd_);                             // Eq. (31)
  out.tau_s_mps2 = SmoothTerm(in, kp_, kd_);                                    // Eq. (34)
  for (int l = 0; l < 3; ++l) out.u_mps2[l] = -eta_ * Sign(out.s[l]);          // Eq. (36)
  out.tau_f_mps2 = state.tau_f_mps2;                                            // Eq. (35)
  out.tau_mps2 = out.tau_s_mps2 + out.tau_f_mps2;                               // Eq. (33)
  out.next.tau_f_mps2 = decay_ * state.tau_f_mps2 + gain_ * out.u_mps2;
  return out;
}

Smc::Smc(double slope, double eta) : slope_(slope), eta_(eta) {
  RequirePositive("surface slope (lambda)", slope);
  RequirePositive("eta", eta);
}

ControllerOutput Smc::Step(const ControllerState& state, const ControllerInput& in) const {
  ControllerOutput out;
  out.s = FirstOrderSurface(in.coupled, slope_);
  out.tau_s_mps2 = in.desired.a_mps2 - slope_ * in.own.e_dot;
  for (int l = 0; l < 3; ++l) out.u_mps2[l] = -eta_ * Sign(out.s[l]);
  out.tau_f_mps2 = out.u_mps2;
  out.tau_mps2 = out.tau_s_mps2 + out.tau_f_mps2;
  out.next = state;
  return out;
}

SatSmc::SatSmc(double slope, double eta, double boundary_layer)
    : slope_(slope), eta_(eta), boundary_layer_(boundary_layer) {
  RequirePositive("surface slope (lambda)", slope);
  RequirePositive("eta", eta);
  RequirePositive("boundary layer", boundary_layer);
}

ControllerOutput SatSmc::Step(const ControllerState& state, const ControllerInput& in) const {
  ControllerOutput out;
  out.s = FirstOrderSurface(in.coupled, slope_);
  out.tau_s_mps2 = in.desired.a_mps2 - slope_ * in.own.e_dot;
  for (int l = 0; l < 3; ++l) {
    out.u_mps2[l] = -eta_ * std::clamp(out.s[l] / boundary_layer_, -1.0, 1.0);
  }
  out.tau_f_mps2 = out.u_mps2;
  out.tau_mps2 = out.tau_s_mps2 + out.tau_f_mps2;
  out.next = state;
  return out;
}

Pd::Pd(double kp, double kd) : kp_(kp), kd_(kd) {
  RequirePositive("kp", kp);
  RequirePositive("kd", kd);
}

ControllerOutput Pd::Step(const ControllerState& state, const ControllerInput& in) const {
  ControllerOutput out;
  out.s = SecondOrderSurface(in.coupled, kp_, kd_);
  out.tau_s_mps2 = SmoothTerm(in, kp_, kd_);
  out.tau_mps2 = out.tau_s_mps2;
  out.next = state;
  return out;
}

}  // namespace swarm::core
