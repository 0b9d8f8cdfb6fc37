#include "core/scenario.h"

#include "core/implicit_super_twisting.h"
#include "core/super_twisting.h"

#include <cmath>
#include <stdexcept>

namespace swarm::core {

int Timing::substeps() const {
  const double ratio = control_period_s / physics_step_s;
  const long n = std::lround(ratio);
  SWARM_ASSERT(n >= 1 && std::abs(ratio - n) < 1e-9 * ratio);
  return static_cast<int>(n);
}

long Timing::control_steps() const { return std::lround(horizon_s / control_period_s); }

bool ControllerSpec::Has(ControllerType t) const {
  switch (t) {
    case ControllerType::kLpfSmc: return has_lpf && has_pd;
    case ControllerType::kPd: return has_pd;
    case ControllerType::kSmc: return has_smc;
    case ControllerType::kSatSmc: return has_sat;
    case ControllerType::kSuperTwisting:
    case ControllerType::kImplicitSuperTwisting: return has_sta;
  }
  return false;
}

const char* ControllerSpec::Blocks(ControllerType t) {
  switch (t) {
    case ControllerType::kLpfSmc: return "gains { kp kd } and lpf_smc { eta zeta }";
    case ControllerType::kPd: return "gains { kp kd }";
    case ControllerType::kSmc: return "smc { slope eta }";
    case ControllerType::kSatSmc: return "sat_smc { slope eta boundary_layer }";
    case ControllerType::kSuperTwisting:
    case ControllerType::kImplicitSuperTwisting: return "super_twisting { slope k1 k2 }";
  }
  return "";
}

AircraftInputs InitialInputs(const VehicleSpec& v) {
  return PointMassPlant::TrimInputs(StateFromPositionVelocity(v.p0_m, v.v0_mps));
}

std::unique_ptr<Controller> MakeController(const Scenario& s, int index) {
  const ControllerSpec& c = s.controller;
  const double zeta = s.vehicles.at(index).zeta;
  if (!c.Has(c.type)) {
    throw std::invalid_argument(ControllerName(c.type) + " needs " + ControllerSpec::Blocks(c.type));
  }
  switch (c.type) {
    case ControllerType::kLpfSmc:
      return std::make_unique<LpfSmc>(c.kp, c.kd, c.eta_lpf, zeta, s.timing.control_period_s);
    case ControllerType::kPd:
      return std::make_unique<Pd>(c.kp, c.kd);
    case ControllerType::kSmc:
      return std::make_unique<Smc>(c.smc_slope, c.smc_eta);
    case ControllerType::kSatSmc:
      return std::make_unique<SatSmc>(c.sat_slope, c.sat_eta, c.sat_boundary);
    case ControllerType::kSuperTwisting:
      return std::make_unique<SuperTwisting>(c.sta_slope, c.sta_k1, c.sta_k2, s.timing.control_period_s);
    case ControllerType::kImplicitSuperTwisting:
      // h_ii = lambda_i + sum_j a_ij: the weight of u_i in s_i' (Eq. 28).
      return std::make_unique<ImplicitSuperTwisting>(c.sta_slope, c.sta_k1, c.sta_k2, s.timing.control_period_s,
                                                     s.graph->HDiagonal(index));
  }
  throw std::invalid_argument("unknown controller type");
}

std::vector<std::string> BoundWarnings(const Scenario& s) {
  std::vector<std::string> out;
  if (!s.has_bounds) return out;
  const ReferenceFrameBounds r = ToReferenceFrame(s.bounds);
  const ControllerSpec& c = s.controller;
  if (c.type == ControllerType::kLpfSmc) {
    for (const VehicleSpec& v : s.vehicles) {
      const std::string w = EtaWarning("vehicle " + std::to_string(v.id) + " lpf_smc", c.eta_lpf,
                                       RequiredEtaLpfSmc(r, v.zeta, s.epsilon),
                                       "Eq. (57): Delta~ + zeta Delta + epsilon");
      if (!w.empty()) out.push_back(w);
    }
  } else if (c.type == ControllerType::kSmc || c.type == ControllerType::kSatSmc) {
    const double eta = c.type == ControllerType::kSmc ? c.smc_eta : c.sat_eta;
    const std::string w = EtaWarning(ControllerName(c.type), eta, RequiredEtaSmc(r, s.epsilon),
                                     "first-order surface: Delta + epsilon");
    if (!w.empty()) out.push_back(w);
  } else if (c.type == ControllerType::kSuperTwisting || c.type == ControllerType::kImplicitSuperTwisting) {
    const std::string w = EtaWarning(ControllerName(c.type), c.sta_k2, RequiredK2SuperTwisting(r, s.epsilon),
                                     "first-order surface, |d'| <= Delta~: k2 > Delta~ + epsilon", "k2");
    if (!w.empty()) out.push_back(w);
  }
  return out;
}

}  // namespace swarm::core
