// The assumptions behind the Eq. (57) guarantee, checked along a flown run
// (issue 15): the wind-frame disturbance b and its rate within the bounds of
// Eqs. (38)-(39), |b_l| <= delta_l and |b_l'| <= delta~_l, and the wind
// frame's angular rate within Omega (Eq. 43 uses it to carry the bounds to
// the reference frame). The engine and the DDS monitor feed the same
// numbers (the plant's truth at every control step) to the same check.
//
// What "b" is here: the disturbance as the controller's model sees it,
// b = R^T (p'' - g) - Gamma(inputs), R the wind frame of the ground
// velocity (Eq. 9 solved for b) and the inputs those the vehicle flies. In
// still air that is the scenario's disturbance itself; in a scenario's wind
// (docs/wind.md) it also holds the crab and the gusts, which the controller
// meets as disturbance. b' is the backward difference of consecutive
// control steps; |omega| = sqrt(chi'^2 + gamma'^2) from v and p''.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/bounds.h"
#include "core/nldi.h"
#include "core/plant.h"
#include "core/scenario.h"
#include "core/types.h"

namespace swarm::core {

// b = R^T (a - g) - Gamma(inputs held) for the measurement `m` (truth: p'',
// chi, gamma and the inputs held while it was taken, m.inputs_held).
Vec3 SeenDisturbance(const Measurement& m);

// |omega| = sqrt(chi'^2 + gamma'^2) [rad/s], the angular rate of the frame
// R(gamma, chi) that follows the velocity v (NED) accelerating at a; 0 when
// the velocity is vertical or zero (chi undefined).
double WindFrameRate(const Vec3& v_mps, const Vec3& a_mps2);

// What was measured along a run, fleet-wide, and against the bounds.
struct AssumptionFigures {
  bool checked = false;            // the scenario has bounds (Bounds block); else only measured
  WindFrameBounds bounds;          // those bounds (checked)
  Vec3 max_abs_b = Vec3::Zero();   // max over vehicles and steps of |b_l| [m/s^2]
  Vec3 max_abs_b_dot = Vec3::Zero();  // of |b_l'| [m/s^3]
  double max_omega_radps = 0.0;
  // Worst ratios to the bounds (max over vehicles, steps and axes): <= 1
  // holds (up to a relative 1e-9 for rounding); infinite for a zero bound
  // exceeded; 0 when not checked.
  double worst_b_ratio = 0.0, worst_b_dot_ratio = 0.0, worst_omega_ratio = 0.0;
  double worst_ratio() const;  // the largest of the three
  bool held() const { return checked && violations.empty(); }
  // One entry per vehicle and bound it violated.
  struct Violation {
    int vehicle = 0;        // id
    std::string bound;      // "delta" (Eq. 38), "delta_dot" (Eq. 39) or "omega"
    double first_t_s = 0.0;  // first step it was exceeded
    double worst = 0.0;      // worst |value| / bound
    double seconds = 0.0;    // control steps exceeded x the period
  };
  std::vector<Violation> violations;  // by vehicle, then bound
};

class AssumptionCheck {
 public:
  // `bounds` null: nothing to check against, the maxima are still measured.
  AssumptionCheck(std::vector<int> vehicle_ids, double control_period_s, const WindFrameBounds* bounds);
  // A scenario's vehicles, control period and bounds (if it gives them).
  explicit AssumptionCheck(const Scenario& s);

  // Vehicle `index` (0-based) at control step `step` (time t_s): its wind-frame
  // disturbance b (SeenDisturbance), velocity and p'' (NED). Per vehicle in
  // step order; b' needs the step before (a gap starts afresh); a step not
  // after the vehicle's last one (a repeated or stale sample) is ignored. Returns a
  // warning for each bound this vehicle exceeds for the first time here,
  // naming the numbers (the first kMaxWarnings of the run, then one saying
  // that Figures() has the rest); empty otherwise.
  std::vector<std::string> Add(size_t index, long step, double t_s, const Vec3& b, const Vec3& v_mps,
                               const Vec3& a_mps2);

  AssumptionFigures Figures() const;

  static constexpr size_t kMaxWarnings = 20;

 private:
  struct PerVehicle {
    long last_step = -2;
    Vec3 last_b = Vec3::Zero();
    // delta, delta_dot, omega
    double first_t[3] = {-1.0, -1.0, -1.0};
    double worst[3] = {0.0, 0.0, 0.0};
    long steps[3] = {0, 0, 0};
  };
  std::vector<int> ids_;
  double period_;
  bool checked_;
  WindFrameBounds bounds_;
  std::vector<PerVehicle> v_;
  Vec3 max_b_ = Vec3::Zero(), max_b_dot_ = Vec3::Zero();
  double max_omega_ = 0.0;
  size_t warned_ = 0;
};

}  // namespace swarm::core
