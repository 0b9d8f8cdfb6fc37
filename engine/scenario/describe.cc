#include "engine/scenario/describe.h"

#include <sstream>

#include "core/bounds.h"

namespace swarm::engine {

std::vector<std::pair<int, int>> GraphEdges(const core::Scenario& s) {
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < s.graph->size(); ++i) {
    for (int j : s.graph->neighbours(i)) {
      if (j > i) edges.emplace_back(i + 1, j + 1);
    }
  }
  return edges;
}

std::string DescribeScenario(const LoadedScenario& ls) {
  const core::Scenario& s = ls.scenario;
  std::ostringstream o;
  o << "scenario " << s.name << " (" << ls.path << ", fnv1a64 " << ls.hash << ")\n";
  o << "  timing: RK4 step " << s.timing.physics_step_s << " s, control period " << s.timing.control_period_s
    << " s (" << s.timing.substeps() << " substeps), horizon " << s.timing.horizon_s << " s ("
    << s.timing.control_steps() << " control steps)\n";
  o << "  vehicles: " << s.vehicles.size() << "\n";
  for (const core::VehicleSpec& v : s.vehicles) {
    o << "    " << v.id << ": p0 = [" << v.p0_m.transpose() << "] m, v0 = [" << v.v0_mps.transpose()
      << "] m/s, lambda = " << s.graph->lambda(v.id - 1) << ", zeta = " << v.zeta << ", neighbours {";
    const auto& nb = s.graph->neighbours(v.id - 1);
    for (size_t k = 0; k < nb.size(); ++k) o << (k ? ", " : "") << nb[k] + 1;
    o << "}\n";
  }
  o << "  H = Lambda + L:\n" << s.graph->H() << "\n";
  const core::ControllerSpec& c = s.controller;
  o << "  controller: " << core::ControllerName(c.type);
  if (c.has_pd) o << "; gains kp = " << c.kp << ", kd = " << c.kd;
  if (c.has_lpf) o << "; lpf_smc eta = " << c.eta_lpf;
  if (c.has_smc) o << "; smc slope = " << c.smc_slope << ", eta = " << c.smc_eta;
  if (c.has_sat) o << "; sat_smc slope = " << c.sat_slope << ", eta = " << c.sat_eta << ", boundary " << c.sat_boundary;
  if (c.has_sta) o << "; super_twisting slope = " << c.sta_slope << ", k1 = " << c.sta_k1 << ", k2 = " << c.sta_k2;
  o << "\n";
  if (s.has_bounds) {
    const core::ReferenceFrameBounds r = core::ToReferenceFrame(s.bounds);
    o << "  bounds: |delta| = " << r.delta << ", Delta~ = |delta~| + Omega |delta| = " << r.delta_dot
      << " (Eqs. 41, 44), epsilon = " << s.epsilon << "\n";
    o << "    Eq. (57) eta >= Delta~ + zeta Delta + epsilon = "
      << core::RequiredEtaLpfSmc(r, s.vehicles.front().zeta, s.epsilon) << " (zeta of vehicle 1); configured "
      << c.eta_lpf << "\n";
    o << "    first-order SMC eta >= Delta + epsilon = " << core::RequiredEtaSmc(r, s.epsilon);
    if (c.has_smc) o << "; configured " << c.smc_eta;
    o << "\n";
  }
  const core::ActuatorLimits& a = s.actuators;
  if (!a.enabled) {
    o << "  actuators: ideal (the paper)\n";
  } else {
    constexpr double kDeg = 57.295779513082321;
    o << "  actuators (docs/actuators.md): (T-D)/m in [" << a.thrust_minus_drag_min_mps2 << ", "
      << a.thrust_minus_drag_max_mps2 << "] m/s^2 at " << a.thrust_minus_drag_rate_mps3 << " m/s^3, n in ["
      << a.load_factor_min << ", " << a.load_factor_max << "] at " << a.load_factor_rate_per_s << " /s, |phi| <= "
      << a.bank_max_rad * kDeg << " deg at " << a.bank_rate_radps * kDeg << " deg/s; anti-windup "
      << (a.anti_windup ? "on (conditional integration)" : "off") << "\n";
  }
  if (s.wind == nullptr) {
    o << "  wind: still air (the paper)\n";
  } else {
    o << "  wind (docs/wind.md): steady [" << s.wind->steady_mps.transpose() << "] m/s (NED), "
      << s.wind->gusts.size() << " discrete gust(s)";
    for (const core::DiscreteGust& g : s.wind->gusts) {
      o << "; [" << g.amplitude_mps.transpose() << "] m/s over 2 x " << g.gradient_m << " m from " << g.start_m
        << " m along [" << g.normal.transpose() << "]";
    }
    o << "\n";
  }
  const core::SensorSpec& ss = s.sensors;
  if (ss.perfect()) {
    o << "  sensors: perfect (the paper)\n";
  } else {
    const double T = s.timing.control_period_s;
    o << "  sensors (docs/sensors.md): position sigma " << ss.position_sigma_m << " m every "
      << ss.interval_steps[0] * T << " s (dead-reckoned between fixes), velocity sigma " << ss.velocity_sigma_mps
      << " m/s every " << ss.interval_steps[1] * T << " s, acceleration sigma " << ss.accel_sigma_mps2
      << " m/s^2 every " << ss.interval_steps[2] * T << " s, bias ";
    if (ss.has_accel_bias) {
      o << "[" << ss.accel_bias_mps2.transpose() << "] m/s^2 (given)";
    } else {
      o << "sigma " << ss.accel_bias_sigma_mps2 << " m/s^2 (drawn per vehicle and axis)";
    }
    o << ", seed " << ss.seed << "\n";
    // Only the LPF-SMC's second-order surface (Eq. 31) reads the acceleration.
    if (c.type == core::ControllerType::kLpfSmc && c.has_pd && (ss.has_accel_bias || ss.accel_bias_sigma_mps2 > 0.0)) {
      const double b = ss.has_accel_bias ? ss.accel_bias_mps2.cwiseAbs().maxCoeff() : ss.accel_bias_sigma_mps2;
      o << "    an accelerometer bias b gives a steady error of about b / kp = " << b / c.kp
        << " m on the second-order surface (Eq. 31; " << (ss.has_accel_bias ? "its largest axis" : "one sigma")
        << ")\n";
    }
  }
  for (const std::string& w : core::BoundWarnings(s)) o << "  warning: " << w << "\n";
  return o.str();
}

}  // namespace swarm::engine
