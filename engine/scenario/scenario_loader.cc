#include "engine/scenario/scenario_loader.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/wind.h"

namespace swarm::engine {
namespace {

namespace pb = google::protobuf;
using TextFormat = pb::TextFormat;

class Collector : public pb::io::ErrorCollector {
 public:
  void AddError(int line, pb::io::ColumnNumber column, const std::string& message) override {
    if (first_.empty()) {
      first_ = std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
    }
  }
  void AddWarning(int, pb::io::ColumnNumber, const std::string&) override {}
  const std::string& first() const { return first_; }

 private:
  std::string first_;
};

// Locates fields of a parsed message in the file, for error messages.
class Where {
 public:
  Where(const std::string* file, const pb::Message* msg, const TextFormat::ParseInfoTree* tree,
        std::string path, int line)
      : file_(file), msg_(msg), tree_(tree), path_(std::move(path)), line_(line) {}

  const pb::FieldDescriptor* Field(const char* name) const {
    const pb::FieldDescriptor* f = msg_->GetDescriptor()->FindFieldByName(name);
    SWARM_ASSERT(f != nullptr);
    return f;
  }
  int LineOf(const char* name, int index = -1) const {
    if (tree_ == nullptr) return line_;
    const pb::FieldDescriptor* f = Field(name);
    const int i = f->is_repeated() ? (index < 0 ? 0 : index) : -1;
    const TextFormat::ParseLocation loc = tree_->GetLocation(f, i);
    return loc.line >= 0 ? loc.line + 1 : line_;
  }
  Where Child(const char* name, const pb::Message& child, int index = -1) const {
    const pb::FieldDescriptor* f = Field(name);
    const TextFormat::ParseInfoTree* sub =
        tree_ ? tree_->GetTreeForNested(f, f->is_repeated() ? index : -1) : nullptr;
    std::string p = Join(name, index);
    return Where(file_, &child, sub, p, LineOf(name, index));
  }
  [[noreturn]] void Fail(const char* name, int index, const std::string& expected) const {
    throw ScenarioError(*file_ + ":" + std::to_string(LineOf(name, index)) + ": " + Join(name, index) +
                        ": " + expected);
  }
  [[noreturn]] void FailHere(const std::string& expected) const {
    throw ScenarioError(*file_ + ":" + std::to_string(line_) + ": " + (path_.empty() ? "scenario" : path_) +
                        ": " + expected);
  }

 private:
  std::string Join(const char* name, int index) const {
    std::string s = path_.empty() ? name : path_ + "." + name;
    if (index >= 0) s += "[" + std::to_string(index) + "]";
    return s;
  }
  const std::string* file_;
  const pb::Message* msg_;
  const TextFormat::ParseInfoTree* tree_;
  std::string path_;
  int line_;
};

std::string Num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
// A limit, as written in docs/conventions.md (1e+06, 0.001).
std::string Lim(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// The limits of every numeric field (docs/conventions.md, "Input ranges"):
// wide enough for any fixed-wing formation, narrow enough that no value
// overflows, loses all precision or asks for unbounded memory on the way.
constexpr double kMaxPosition_m = 1e7;       // |component| of a position (10 000 km)
constexpr double kMaxSpeed_mps = 1e3;        // |component| of a velocity, and speeds
constexpr double kMaxAccel_mps2 = 1e3;       // disturbances and their bounds
constexpr double kMaxRate_radps = 1e3;       // angular frequencies
constexpr double kMaxAngle_rad = 1e3;        // phases and courses (any number of turns, still precise)
constexpr double kMaxGamma_rad = 1.5;        // flight-path angles: |gamma| < pi/2 with margin
constexpr double kMaxGain = 1e6;             // gains, weights, eta, slopes, boundary layers
constexpr double kMaxLength_m = 1e6;         // amplitudes, radii, clearances
constexpr double kMaxZeta_radps = 1e4;       // LPF cut-off
constexpr double kMinPhysicsStep_s = 1e-6, kMaxPhysicsStep_s = 1.0;
constexpr double kMaxControlPeriod_s = 60.0;
constexpr double kMaxHorizon_s = 1e6;
constexpr double kMaxControlSteps = 1e7;     // horizon / control period
constexpr double kMaxPhysicsSteps = 1e9;     // control steps x substeps, per vehicle
constexpr double kMaxVehicleSteps = 2e7;     // (control steps + 1) x vehicles: the records kept in memory
constexpr int kMaxVehicles = 10000;
constexpr double kMaxKnotInterval_s = 1e6;
constexpr double kMaxDelay_s = 60.0;         // link latency, jitter and age limits
constexpr int kMaxFaults = 10000;            // entries of the faults block

// v within [-max_abs, max_abs], finite.
double Finite(const Where& w, const char* name, double v, double max_abs) {
  if (!std::isfinite(v) || std::abs(v) > max_abs) {
    w.Fail(name, -1, "expected a finite number within +-" + Lim(max_abs) + ", got " + Num(v));
  }
  return v;
}
// v in (0, max], present.
double Positive(const Where& w, const char* name, bool has, double v, double max) {
  if (!has) w.Fail(name, -1, "missing; expected a number > 0");
  if (!(v > 0.0) || !(v <= max)) w.Fail(name, -1, "expected a number in (0, " + Lim(max) + "], got " + Num(v));
  return v;
}
// v in [lo, hi].
double Within(const Where& w, const char* name, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi)) w.Fail(name, -1, "expected a number in [" + Lim(lo) + ", " + Lim(hi) + "], got " + Num(v));
  return v;
}

core::Vec3 Vec(const Where& w, const char* name, const pb::RepeatedField<double>& f, double max_abs) {
  if (f.size() != 3) w.Fail(name, -1, "expected 3 values [x, y, z], got " + std::to_string(f.size()));
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(f.Get(i)) || std::abs(f.Get(i)) > max_abs) {
      w.Fail(name, i, "expected a finite number within +-" + Lim(max_abs) + ", got " + Num(f.Get(i)));
    }
  }
  return core::Vec3(f.Get(0), f.Get(1), f.Get(2));
}

core::Signal ToSignal(const Where& w, const config::Signal& s) {
  std::vector<core::Sinusoid> sins;
  for (int i = 0; i < s.sin_size(); ++i) {
    const Where ws = w.Child("sin", s.sin(i), i);
    const auto& q = s.sin(i);
    sins.push_back({Finite(ws, "amplitude", q.amplitude(), kMaxLength_m),
                    Finite(ws, "omega_radps", q.omega_radps(), kMaxRate_radps),
                    Finite(ws, "phase_rad", q.phase_rad(), kMaxAngle_rad)});
  }
  return core::Signal(Finite(w, "offset", s.offset(), kMaxLength_m), Finite(w, "rate", s.rate(), kMaxSpeed_mps), sins);
}

// Each vehicle draws its own sequence from the scenario's seed.
uint64_t VehicleSeed(uint64_t seed, uint64_t vehicle_id) { return seed * 1000003ull + vehicle_id; }

// The quasi-steady gust derivatives of a Dryden or a wind block (the same
// fields in both).
template <class Block>
core::GustResponse ToGustResponse(const Where& w, const Block& r) {
  core::GustResponse g;
  g.mass_kg = Positive(w, "mass_kg", true, r.mass_kg(), 1e6);
  g.wing_area_m2 = Positive(w, "wing_area_m2", true, r.wing_area_m2(), 1e4);
  g.air_density_kgpm3 = Positive(w, "air_density_kgpm3", true, r.air_density_kgpm3(), 10.0);
  g.drag_coefficient = Within(w, "drag_coefficient", r.drag_coefficient(), 0.0, 10.0);
  g.lift_slope_per_rad = Within(w, "lift_slope_per_rad", r.lift_slope_per_rad(), 0.0, 100.0);
  g.side_force_slope_per_rad = Within(w, "side_force_slope_per_rad", r.side_force_slope_per_rad(), -100.0, 0.0);
  return g;
}

std::shared_ptr<const core::Disturbance> ToDisturbance(const Where& w, const config::Disturbance& d,
                                                        uint64_t vehicle_id) {
  using D = config::Disturbance;
  switch (d.kind_case()) {
    case D::kPaper: {
      const Where wp = w.Child("paper", d.paper());
      const double a = Finite(wp, "amplitude_mps2", d.paper().amplitude_mps2(), kMaxAccel_mps2);
      const double om = Finite(wp, "omega_radps", d.paper().omega_radps(), kMaxRate_radps);
      return std::make_shared<core::SinusoidalDisturbance>(core::Vec3::Constant(a), core::Vec3::Constant(om),
                                                           core::Vec3::Zero());
    }
    case D::kConstant:
      return std::make_shared<core::ConstantDisturbance>(
          Vec(w.Child("constant", d.constant()), "b_mps2", d.constant().b_mps2(), kMaxAccel_mps2));
    case D::kSinusoidal: {
      const Where ws = w.Child("sinusoidal", d.sinusoidal());
      return std::make_shared<core::SinusoidalDisturbance>(
          Vec(ws, "amplitude_mps2", d.sinusoidal().amplitude_mps2(), kMaxAccel_mps2),
          Vec(ws, "omega_radps", d.sinusoidal().omega_radps(), kMaxRate_radps),
          Vec(ws, "phase_rad", d.sinusoidal().phase_rad(), kMaxAngle_rad));
    }
    case D::kBoundedRandom: {
      const Where wr = w.Child("bounded_random", d.bounded_random());
      const auto& r = d.bounded_random();
      const core::Vec3 bound = Vec(wr, "bound_mps2", r.bound_mps2(), kMaxAccel_mps2);
      if ((bound.array() < 0.0).any()) wr.Fail("bound_mps2", -1, "expected bounds >= 0");
      return std::make_shared<core::BoundedRandomDisturbance>(
          bound, Positive(wr, "knot_interval_s", r.has_knot_interval_s(), r.knot_interval_s(), kMaxKnotInterval_s),
          VehicleSeed(r.seed(), vehicle_id));
    }
    case D::kDryden: {
      const Where wd = w.Child("dryden", d.dryden());
      const auto& r = d.dryden();
      const double airspeed = Positive(wd, "airspeed_mps", true, r.airspeed_mps(), kMaxSpeed_mps);
      core::DrydenParameters p;
      if (r.sigma_mps_size() > 0 || r.scale_length_m_size() > 0) {
        // Both or neither: half of the model from the handbook and half given is a mistake.
        if (r.sigma_mps_size() == 0) wd.Fail("sigma_mps", -1, "missing; expected 3 values with scale_length_m");
        if (r.scale_length_m_size() == 0) wd.Fail("scale_length_m", -1, "missing; expected 3 values with sigma_mps");
        p.sigma_mps = Vec(wd, "sigma_mps", r.sigma_mps(), kMaxSpeed_mps);
        p.scale_m = Vec(wd, "scale_length_m", r.scale_length_m(), kMaxLength_m);
        if ((p.sigma_mps.array() < 0.0).any()) wd.Fail("sigma_mps", -1, "expected intensities >= 0");
        if (!(p.scale_m.array() > 0.0).all()) wd.Fail("scale_length_m", -1, "expected scale lengths > 0");
      } else {
        using L = config::Disturbance::Dryden;
        const double h =
            Within(wd, "altitude_m", r.altitude_m(), core::kDrydenLowAltitudeMin_m + 1e-9, core::kDrydenMaxAltitude_m);
        const core::TurbulenceLevel level = r.level() == L::LIGHT    ? core::TurbulenceLevel::kLight
                                            : r.level() == L::SEVERE ? core::TurbulenceLevel::kSevere
                                                                     : core::TurbulenceLevel::kModerate;
        p = core::DrydenAtAltitude(h, level);
      }
      const core::GustResponse g = ToGustResponse(wd, r);
      const double interval =
          Within(wd, "sample_interval_s", r.sample_interval_s(), 1e-4, 10.0);
      try {
        return std::make_shared<core::DrydenTurbulence>(p, airspeed, g, interval, VehicleSeed(r.seed(), vehicle_id));
      } catch (const std::invalid_argument& e) {  // extreme but in-range numbers (a filter not positive definite)
        wd.FailHere(std::string("a usable Dryden model; ") + e.what());
      }
    }
    case D::kNone:
    case D::KIND_NOT_SET:
      return std::make_shared<core::ConstantDisturbance>(core::Vec3::Zero());
  }
  return nullptr;
}

std::shared_ptr<const core::Leader> ToLeader(const Where& w, const config::Leader& l) {
  using L = config::Leader;
  std::shared_ptr<const core::Trajectory> traj;
  switch (l.kind_case()) {
    case L::kPaper: {
      const auto& p = l.paper();
      const Where wp = w.Child("paper", p);
      traj = std::make_shared<core::PaperTrajectory>(
          Finite(wp, "x0_m", p.x0_m(), kMaxPosition_m), Positive(wp, "vx_mps", true, p.vx_mps(), kMaxSpeed_mps),
          Finite(wp, "y_amplitude_m", p.y_amplitude_m(), kMaxLength_m),
          Finite(wp, "y_omega_radps", p.y_omega_radps(), kMaxRate_radps),
          Within(wp, "gamma_rad", p.gamma_rad(), -kMaxGamma_rad, kMaxGamma_rad), Finite(wp, "z0_m", p.z0_m(), kMaxPosition_m));
      break;
    }
    case L::kStraight: {
      const auto& s = l.straight();
      const Where ws = w.Child("straight", s);
      traj = std::make_shared<core::StraightTrajectory>(
          Vec(ws, "start_m", s.start_m(), kMaxPosition_m),
          Positive(ws, "speed_mps", s.has_speed_mps(), s.speed_mps(), kMaxSpeed_mps),
          Finite(ws, "course_rad", s.course_rad(), kMaxAngle_rad),
          Within(ws, "gamma_rad", s.gamma_rad(), -kMaxGamma_rad, kMaxGamma_rad));
      break;
    }
    case L::kHelix: {
      const auto& h = l.helix();
      const Where wh = w.Child("helix", h);
      if (h.direction() != 1 && h.direction() != -1) wh.Fail("direction", -1, "expected +1 or -1");
      traj = std::make_shared<core::HelixTrajectory>(
          Vec(wh, "center_m", h.center_m(), kMaxPosition_m),
          Positive(wh, "radius_m", h.has_radius_m(), h.radius_m(), kMaxLength_m),
          Positive(wh, "horizontal_speed_mps", h.has_horizontal_speed_mps(), h.horizontal_speed_mps(), kMaxSpeed_mps),
          Within(wh, "gamma_rad", h.gamma_rad(), -kMaxGamma_rad, kMaxGamma_rad), h.direction(),
          Finite(wh, "phase_rad", h.phase_rad(), kMaxAngle_rad));
      break;
    }
    case L::kWaypoints: {
      const Where ww = w.Child("waypoints", l.waypoints());
      std::vector<double> ts;
      std::vector<core::Vec3> ps;
      for (int i = 0; i < l.waypoints().waypoint_size(); ++i) {
        const auto& p = l.waypoints().waypoint(i);
        const Where wi = ww.Child("waypoint", p, i);
        if (i > 0 && !(p.t_s() > ts.back())) wi.Fail("t_s", -1, "expected times increasing strictly");
        ts.push_back(Within(wi, "t_s", p.t_s(), -kMaxHorizon_s, kMaxHorizon_s));
        ps.push_back(Vec(wi, "position_m", p.position_m(), kMaxPosition_m));
      }
      if (ts.size() < 2) ww.FailHere("expected at least 2 waypoints");
      traj = std::make_shared<core::WaypointTrajectory>(ts, ps);
      break;
    }
    case L::KIND_NOT_SET:
      w.FailHere("missing trajectory; expected one of paper, straight, helix, waypoints");
  }
  core::Signal roll;
  if (l.has_roll_rad()) roll = ToSignal(w.Child("roll_rad", l.roll_rad()), l.roll_rad());
  return std::make_shared<core::Leader>(traj, roll);
}

// One direction of a link (docs/network.md).
core::LinkModel ToLink(const Where& w, const config::Link& l, bool leader) {
  core::LinkModel m;
  m.latency_s = Within(w, "latency_s", l.latency_s(), 0.0, kMaxDelay_s);
  m.jitter_s = Within(w, "jitter_s", l.jitter_s(), 0.0, kMaxDelay_s);
  m.loss = Within(w, "loss", l.loss(), 0.0, 1.0);
  if (l.has_bursty()) {
    if (l.has_loss()) w.Fail("bursty", -1, "expected either loss or bursty, not both (bursty replaces loss)");
    const Where wb = w.Child("bursty", l.bursty());
    m.bursty = true;
    if (!l.bursty().has_p_good_bad()) wb.Fail("p_good_bad", -1, "missing; expected a probability per step in [0, 1]");
    if (!l.bursty().has_p_bad_good()) wb.Fail("p_bad_good", -1, "missing; expected a probability per step in [0, 1]");
    m.p_good_bad = Within(wb, "p_good_bad", l.bursty().p_good_bad(), 0.0, 1.0);
    m.p_bad_good = Within(wb, "p_bad_good", l.bursty().p_bad_good(), 0.0, 1.0);
    m.loss_good = Within(wb, "loss_good", l.bursty().loss_good(), 0.0, 1.0);
    m.loss_bad = Within(wb, "loss_bad", l.bursty().loss_bad(), 0.0, 1.0);
  }
  if (l.has_range_m() && leader) w.Fail("range_m", -1, "the leader is virtual: its links have no range");
  if (l.has_range_m()) m.range_m = Positive(w, "range_m", true, l.range_m(), kMaxLength_m);
  return m;
}

// The sensors block; sample intervals in whole control periods.
core::SensorSpec ToSensors(const Where& w, const config::Sensors& c, double period) {
  core::SensorSpec s;
  const auto sigma = [&](const char* name, double v, double max) { return Within(w, name, v, 0.0, max); };
  s.position_sigma_m = sigma("position_sigma_m", c.position_sigma_m(), kMaxLength_m);
  s.velocity_sigma_mps = sigma("velocity_sigma_mps", c.velocity_sigma_mps(), kMaxSpeed_mps);
  s.accel_sigma_mps2 = sigma("accel_sigma_mps2", c.accel_sigma_mps2(), kMaxAccel_mps2);
  s.accel_bias_sigma_mps2 = sigma("accel_bias_sigma_mps2", c.accel_bias_sigma_mps2(), kMaxAccel_mps2);
  if (c.accel_bias_mps2_size() > 0) {
    if (c.has_accel_bias_sigma_mps2()) {
      w.Fail("accel_bias_mps2", -1, "given with accel_bias_sigma_mps2; expected one of them (a given or a drawn bias)");
    }
    s.has_accel_bias = true;
    s.accel_bias_mps2 = Vec(w, "accel_bias_mps2", c.accel_bias_mps2(), kMaxAccel_mps2);
  }
  // Sample intervals: whole numbers of control periods.
  const auto interval = [&](const char* name, bool has, double v) -> long {
    if (!has) return 1;
    const double steps = Positive(w, name, true, v, kMaxHorizon_s) / period;
    if (steps < 1.0 - 1e-9 || std::abs(steps - std::round(steps)) > 1e-6) {
      w.Fail(name, -1, "expected a whole multiple of the control period (" + Num(period) + " s), got " + Num(v));
    }
    return static_cast<long>(std::round(steps));
  };
  s.interval_steps = {interval("position_interval_s", c.has_position_interval_s(), c.position_interval_s()),
                      interval("velocity_interval_s", c.has_velocity_interval_s(), c.velocity_interval_s()),
                      interval("accel_interval_s", c.has_accel_interval_s(), c.accel_interval_s())};
  s.seed = c.seed();
  return s;
}

// The actuators block (docs/actuators.md): bounds that admit every
// vehicle's trim at its initial state (the inputs held before its first
// command), rates > 0 or inf.
core::ActuatorLimits ToActuators(const Where& w, const config::Actuators& c, const core::Scenario& s) {
  constexpr double kDeg = 0.017453292519943295;
  constexpr double kMaxLoadFactor = 100.0;
  core::ActuatorLimits a;
  a.enabled = true;
  a.thrust_minus_drag_min_mps2 = Finite(w, "thrust_minus_drag_min_mps2", c.thrust_minus_drag_min_mps2(), kMaxAccel_mps2);
  a.thrust_minus_drag_max_mps2 = Finite(w, "thrust_minus_drag_max_mps2", c.thrust_minus_drag_max_mps2(), kMaxAccel_mps2);
  if (!(a.thrust_minus_drag_max_mps2 > a.thrust_minus_drag_min_mps2)) {
    w.Fail("thrust_minus_drag_max_mps2", -1,
           "expected a number > thrust_minus_drag_min_mps2 (" + Num(a.thrust_minus_drag_min_mps2) + "), got " +
               Num(a.thrust_minus_drag_max_mps2));
  }
  a.load_factor_min = Within(w, "load_factor_min", c.load_factor_min(), 0.0, kMaxLoadFactor);
  a.load_factor_max = Within(w, "load_factor_max", c.load_factor_max(), 0.0, kMaxLoadFactor);
  if (!(a.load_factor_max > a.load_factor_min)) {
    w.Fail("load_factor_max", -1,
           "expected a number > load_factor_min (" + Num(a.load_factor_min) + "), got " + Num(a.load_factor_max));
  }
  a.bank_max_rad = Positive(w, "bank_max_deg", true, c.bank_max_deg(), 90.0) * kDeg;
  const auto rate = [&](const char* name, double v) {
    if (!(v > 0.0)) w.Fail(name, -1, "expected a number > 0 (inf: no rate limit), got " + Num(v));
    return v;
  };
  a.thrust_minus_drag_rate_mps3 = rate("thrust_minus_drag_rate_mps3", c.thrust_minus_drag_rate_mps3());
  a.load_factor_rate_per_s = rate("load_factor_rate_per_s", c.load_factor_rate_per_s());
  a.bank_rate_radps = rate("bank_rate_degps", c.bank_rate_degps()) * kDeg;
  a.anti_windup = c.anti_windup();
  // Every vehicle starts from its trim: the bounds must admit it.
  for (const core::VehicleSpec& v : s.vehicles) {
    const core::AircraftInputs t = core::InitialInputs(v);
    const auto outside = [&](const char* field, const char* what, double value) {
      w.Fail(field, -1,
             "expected bounds that admit vehicle " + std::to_string(v.id) + "'s trim at its initial state (" + what +
                 " = " + Num(value) + ")");
    };
    if (t.thrust_minus_drag_per_mass_mps2 < a.thrust_minus_drag_min_mps2) {
      outside("thrust_minus_drag_min_mps2", "(T-D)/m", t.thrust_minus_drag_per_mass_mps2);
    }
    if (t.thrust_minus_drag_per_mass_mps2 > a.thrust_minus_drag_max_mps2) {
      outside("thrust_minus_drag_max_mps2", "(T-D)/m", t.thrust_minus_drag_per_mass_mps2);
    }
    if (t.load_factor < a.load_factor_min) outside("load_factor_min", "n", t.load_factor);
    if (t.load_factor > a.load_factor_max) outside("load_factor_max", "n", t.load_factor);
    if (std::abs(t.bank_rad) > a.bank_max_rad) outside("bank_max_deg", "phi [deg]", t.bank_rad / kDeg);
  }
  return a;
}

// The wind block (docs/wind.md): every vehicle must start with air over its
// wings (its initial velocity against the steady wind).
std::shared_ptr<const core::WindField> ToWind(const Where& w, const config::Wind& c, const core::Scenario& s) {
  auto wind = std::make_shared<core::WindField>();
  if (c.steady_mps_size() > 0) wind->steady_mps = Vec(w, "steady_mps", c.steady_mps(), kMaxSpeed_mps);
  for (int k = 0; k < c.gust_size(); ++k) {
    const Where wg = w.Child("gust", c.gust(k), k);
    const config::Wind::Gust& g = c.gust(k);
    core::DiscreteGust d;
    if (g.normal_size() == 0) wg.Fail("normal", -1, "missing; expected 3 values [x, y, z], not all zero");
    d.normal = Vec(wg, "normal", g.normal(), kMaxLength_m);
    if (!(d.normal.norm() > 0.0)) wg.Fail("normal", -1, "expected a direction, got [0, 0, 0]");
    d.normal.normalize();
    d.start_m = Finite(wg, "start_m", g.start_m(), kMaxLength_m);
    d.gradient_m = Positive(wg, "gradient_m", true, g.gradient_m(), kMaxLength_m);
    if (g.amplitude_mps_size() == 0) wg.Fail("amplitude_mps", -1, "missing; expected 3 values [x, y, z] (NED)");
    d.amplitude_mps = Vec(wg, "amplitude_mps", g.amplitude_mps(), kMaxSpeed_mps);
    wind->gusts.push_back(d);
  }
  wind->response = ToGustResponse(w, c);
  for (const core::VehicleSpec& v : s.vehicles) {
    const double airspeed = (v.v0_mps - wind->steady_mps).norm();
    if (!(airspeed >= 2.0 * core::kMinAirspeed_mps)) {
      w.Fail("steady_mps", -1,
             "expected a wind that leaves vehicle " + std::to_string(v.id) + " air over its wings at the start (" +
                 "airspeed " + Num(airspeed) + " m/s, at least " + Num(2.0 * core::kMinAirspeed_mps) + " m/s)");
    }
  }
  return wind;
}

// The network and faults blocks, checked against the graph and the horizon.
void ToNetwork(const Where& w, const config::Scenario& p, core::Scenario* s) {
  core::NetworkSpec& net = s->network;
  const int n = static_cast<int>(s->vehicles.size());
  const double period = s->timing.control_period_s, horizon = s->timing.horizon_s;
  const auto vehicle = [&](const Where& wf, const char* field, uint32_t id) {
    if (id < 1 || id > static_cast<uint32_t>(n)) {
      wf.Fail(field, -1, "expected a vehicle id in 1.." + std::to_string(n) + ", got " + std::to_string(id));
    }
    return static_cast<int>(id) - 1;
  };
  const auto is_edge = [&](int a, int b) { return s->graph->weight(a, b) > 0.0; };
  // The age limits in steps, from the defaults when there is no network block.
  const auto age_steps = [&](double age_s) { return static_cast<long>(std::floor(age_s / period + 1e-9)); };
  net.max_age_steps = age_steps(config::Network::default_instance().max_age_s());
  net.leader_max_age_steps = age_steps(config::Network::default_instance().leader_max_age_s());
  if (p.has_network()) {
    const config::Network& c = p.network();
    const Where wn = w.Child("network", c);
    net.seed = c.seed();
    if (c.has_link()) net.link = ToLink(wn.Child("link", c.link()), c.link(), false);
    for (int k = 0; k < c.edge_size(); ++k) {
      const Where we = wn.Child("edge", c.edge(k), k);
      if (!c.edge(k).has_from()) we.FailHere("missing from; expected the sending vehicle's id");
      if (!c.edge(k).has_to()) we.FailHere("missing to; expected the receiving vehicle's id");
      const int a = vehicle(we, "from", c.edge(k).from()), b = vehicle(we, "to", c.edge(k).to());
      if (a == b || !is_edge(a, b)) {
        we.FailHere("(" + std::to_string(a + 1) + " -> " + std::to_string(b + 1) + ") is not an edge of the graph");
      }
      if (!c.edge(k).has_link()) we.Fail("link", -1, "missing; expected link { latency_s ... }");
      if (net.links.count({a, b}) != 0) {
        we.FailHere("(" + std::to_string(a + 1) + " -> " + std::to_string(b + 1) + ") is listed twice");
      }
      net.links[{a, b}] = ToLink(we.Child("link", c.edge(k).link()), c.edge(k).link(), false);
    }
    if (c.has_leader()) net.leader = ToLink(wn.Child("leader", c.leader()), c.leader(), true);
    for (int k = 0; k < c.leader_to_size(); ++k) {
      const Where wl = wn.Child("leader_to", c.leader_to(k), k);
      if (!c.leader_to(k).has_to()) wl.FailHere("missing to; expected the receiving vehicle's id");
      const int b = vehicle(wl, "to", c.leader_to(k).to());
      if (!c.leader_to(k).has_link()) wl.Fail("link", -1, "missing; expected link { latency_s ... }");
      if (net.leader_links.count(b) != 0) wl.FailHere("the leader's link to " + std::to_string(b + 1) + " is listed twice");
      net.leader_links[b] = ToLink(wl.Child("link", c.leader_to(k).link()), c.leader_to(k).link(), true);
    }
    net.max_age_steps = age_steps(Within(wn, "max_age_s", c.max_age_s(), 0.0, kMaxDelay_s));
    net.leader_max_age_steps = age_steps(Within(wn, "leader_max_age_s", c.leader_max_age_s(), 0.0, kMaxDelay_s));
  }
  if (!p.has_faults()) return;
  const config::Faults& f = p.faults();
  const Where wf = w.Child("faults", f);
  const int total = f.fail_size() + f.freeze_size() + f.rejoin_size() + f.cut_size() + f.leader_loss_size();
  if (total > kMaxFaults) {
    wf.FailHere("expected at most " + std::to_string(kMaxFaults) + " faults, got " + std::to_string(total));
  }
  const auto time = [&](const Where& wx, const char* field, bool has, double t) {
    if (!has) wx.Fail(field, -1, "missing; expected a time in [0, " + Num(horizon) + "] s");
    return core::StepAt(Within(wx, field, t, 0.0, horizon), period);
  };
  using Kind = core::Fault::Kind;
  const auto window = [&](const Where& wx, Kind kind, int a, int b, bool has_from, double from, bool has_to, double to) {
    core::Fault x{kind, a, b, time(wx, "from_s", has_from, from), -1};
    if (has_to) {
      x.to = time(wx, "to_s", true, to);
      if (x.to <= x.from) wx.Fail("to_s", -1, "expected a time after from_s (" + Num(from) + " s) by at least one control period");
    }
    net.faults.push_back(x);
  };
  for (int k = 0; k < f.fail_size(); ++k) {
    const Where wx = wf.Child("fail", f.fail(k), k);
    net.faults.push_back({Kind::kFail, vehicle(wx, "vehicle", f.fail(k).vehicle()), -1,
                          time(wx, "t_s", f.fail(k).has_t_s(), f.fail(k).t_s()), -1});
  }
  for (int k = 0; k < f.freeze_size(); ++k) {
    const Where wx = wf.Child("freeze", f.freeze(k), k);
    const auto& x = f.freeze(k);
    if (!x.has_to_s()) wx.Fail("to_s", -1, "missing; a freeze ends (use fail for a vehicle that stops for good)");
    window(wx, Kind::kFreeze, vehicle(wx, "vehicle", x.vehicle()), -1, x.has_from_s(), x.from_s(), true, x.to_s());
  }
  for (int k = 0; k < f.rejoin_size(); ++k) {
    const Where wx = wf.Child("rejoin", f.rejoin(k), k);
    net.faults.push_back({Kind::kRejoin, vehicle(wx, "vehicle", f.rejoin(k).vehicle()), -1,
                          time(wx, "t_s", f.rejoin(k).has_t_s(), f.rejoin(k).t_s()), -1});
  }
  // Per vehicle, in time order, fails and rejoins alternate, starting with a
  // fail: a rejoin restarts a failed vehicle, a fail stops a running one.
  for (int v = 0; v < n; ++v) {
    std::vector<std::pair<long, int>> events;  // (step, +1 fail / -(k + 1) rejoin k)
    for (int k = 0; k < f.fail_size(); ++k) {
      if (static_cast<int>(f.fail(k).vehicle()) - 1 == v) events.push_back({core::StepAt(f.fail(k).t_s(), period), k + 1});
    }
    for (int k = 0; k < f.rejoin_size(); ++k) {
      if (static_cast<int>(f.rejoin(k).vehicle()) - 1 == v) events.push_back({core::StepAt(f.rejoin(k).t_s(), period), -(k + 1)});
    }
    std::sort(events.begin(), events.end());
    bool failed = false;
    long last = -1;
    for (const auto& [step, e] : events) {
      const bool is_fail = e > 0;
      const int k = std::abs(e) - 1;
      const Where wx = is_fail ? wf.Child("fail", f.fail(k), k) : wf.Child("rejoin", f.rejoin(k), k);
      if (step == last) {
        wx.FailHere("vehicle " + std::to_string(v + 1) + " fails or rejoins twice at step " + std::to_string(step) +
                    "; expected one change per control step");
      }
      if (is_fail && failed) {
        wx.FailHere("vehicle " + std::to_string(v + 1) + " fails at " + Num(f.fail(k).t_s()) +
                    " s while already failed; expected a rejoin before it");
      }
      if (!is_fail && !failed) {
        wx.FailHere("vehicle " + std::to_string(v + 1) + " rejoins at " + Num(f.rejoin(k).t_s()) +
                    " s; expected a fail of that vehicle before it (and no other rejoin since)");
      }
      failed = is_fail;
      last = step;
    }
  }
  for (int k = 0; k < f.cut_size(); ++k) {
    const Where wx = wf.Child("cut", f.cut(k), k);
    const auto& x = f.cut(k);
    const int a = vehicle(wx, "a", x.a()), b = vehicle(wx, "b", x.b());
    if (a == b || !is_edge(a, b)) {
      wx.FailHere("(" + std::to_string(a + 1) + ", " + std::to_string(b + 1) + ") is not an edge of the graph");
    }
    window(wx, Kind::kLinkCut, a, b, x.has_from_s(), x.from_s(), x.has_to_s(), x.to_s());
  }
  for (int k = 0; k < f.leader_loss_size(); ++k) {
    const Where wx = wf.Child("leader_loss", f.leader_loss(k), k);
    const auto& x = f.leader_loss(k);
    window(wx, Kind::kLeaderLoss, vehicle(wx, "vehicle", x.vehicle()), -1, x.has_from_s(), x.from_s(), x.has_to_s(),
           x.to_s());
  }
}

core::Scenario Convert(const config::Scenario& p, const Where& w) {
  core::Scenario s;
  s.name = p.name();
  if (s.name.empty()) w.Fail("name", -1, "missing; expected a scenario name");

  // Timing.
  if (!p.has_timing()) w.Fail("timing", -1, "missing; expected timing { horizon_s: ... }");
  const Where wt = w.Child("timing", p.timing());
  s.timing.physics_step_s = Within(wt, "physics_step_s", p.timing().physics_step_s(), kMinPhysicsStep_s, kMaxPhysicsStep_s);
  s.timing.control_period_s = Positive(wt, "control_period_s", true, p.timing().control_period_s(), kMaxControlPeriod_s);
  s.timing.horizon_s = Positive(wt, "horizon_s", p.timing().has_horizon_s(), p.timing().horizon_s(), kMaxHorizon_s);
  const double ratio = s.timing.control_period_s / s.timing.physics_step_s;
  if (ratio < 1.0 - 1e-12 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    wt.Fail("control_period_s", -1, "expected a whole multiple of physics_step_s (" + Num(s.timing.physics_step_s) + ")");
  }
  const double steps = s.timing.horizon_s / s.timing.control_period_s;
  if (std::abs(steps - std::round(steps)) > 1e-6) {
    wt.Fail("horizon_s", -1, "expected a whole multiple of control_period_s (" + Num(s.timing.control_period_s) + ")");
  }
  if (s.timing.control_period_s < s.timing.physics_step_s) {
    wt.Fail("control_period_s", -1, "expected at least physics_step_s (" + Num(s.timing.physics_step_s) + ")");
  }
  if (steps > kMaxControlSteps) {
    wt.Fail("horizon_s", -1, "expected at most " + Lim(kMaxControlSteps) + " control steps (horizon_s / control_period_s), got " + Num(steps));
  }
  if (steps * std::round(ratio) > kMaxPhysicsSteps) {
    wt.Fail("physics_step_s", -1, "expected at most " + Lim(kMaxPhysicsSteps) + " physics steps per vehicle over the horizon, got " +
                                      Num(steps * std::round(ratio)));
  }

  // Controller (before vehicles: the default zeta comes from it).
  if (!p.has_controller()) w.Fail("controller", -1, "missing; expected controller { type: LPF_SMC ... }");
  const auto& c = p.controller();
  const Where wc = w.Child("controller", c);
  core::ControllerSpec& cs = s.controller;
  switch (c.type()) {
    case config::LPF_SMC: cs.type = core::ControllerType::kLpfSmc; break;
    case config::SMC: cs.type = core::ControllerType::kSmc; break;
    case config::PD: cs.type = core::ControllerType::kPd; break;
    case config::SAT_SMC: cs.type = core::ControllerType::kSatSmc; break;
    case config::SUPER_TWISTING: cs.type = core::ControllerType::kSuperTwisting; break;
    case config::IMPLICIT_SUPER_TWISTING: cs.type = core::ControllerType::kImplicitSuperTwisting; break;
    default: wc.Fail("type", -1, "missing; expected LPF_SMC, SMC, PD, SAT_SMC, SUPER_TWISTING or IMPLICIT_SUPER_TWISTING");
  }
  double default_zeta = 1.0;
  if (c.has_gains()) {
    const Where wg = wc.Child("gains", c.gains());
    cs.kp = Positive(wg, "kp", c.gains().has_kp(), c.gains().kp(), kMaxGain);
    cs.kd = Positive(wg, "kd", c.gains().has_kd(), c.gains().kd(), kMaxGain);
    cs.has_pd = true;
  }
  if (c.has_lpf_smc()) {
    const Where wl = wc.Child("lpf_smc", c.lpf_smc());
    cs.eta_lpf = Positive(wl, "eta", c.lpf_smc().has_eta(), c.lpf_smc().eta(), kMaxGain);
    default_zeta = Positive(wl, "zeta", c.lpf_smc().has_zeta(), c.lpf_smc().zeta(), kMaxZeta_radps);
    cs.has_lpf = true;
  }
  if (c.has_smc()) {
    const Where wm = wc.Child("smc", c.smc());
    cs.smc_slope = Positive(wm, "slope", c.smc().has_slope(), c.smc().slope(), kMaxGain);
    cs.smc_eta = Positive(wm, "eta", c.smc().has_eta(), c.smc().eta(), kMaxGain);
    cs.has_smc = true;
  }
  if (c.has_sat_smc()) {
    const Where wm = wc.Child("sat_smc", c.sat_smc());
    cs.sat_slope = Positive(wm, "slope", c.sat_smc().has_slope(), c.sat_smc().slope(), kMaxGain);
    cs.sat_eta = Positive(wm, "eta", c.sat_smc().has_eta(), c.sat_smc().eta(), kMaxGain);
    cs.sat_boundary =
        Positive(wm, "boundary_layer", c.sat_smc().has_boundary_layer(), c.sat_smc().boundary_layer(), kMaxGain);
    cs.has_sat = true;
  }
  if (c.has_super_twisting()) {
    const auto& st = c.super_twisting();
    const Where wm = wc.Child("super_twisting", st);
    cs.sta_slope = Positive(wm, "slope", st.has_slope(), st.slope(), kMaxGain);
    cs.sta_k1 = Positive(wm, "k1", st.has_k1(), st.k1(), kMaxGain);
    cs.sta_k2 = Positive(wm, "k2", st.has_k2(), st.k2(), kMaxGain);
    cs.has_sta = true;
  }
  if (!cs.Has(cs.type)) {
    wc.Fail("type", -1,
            std::string("controller ") + core::ControllerName(cs.type) + " expects " + core::ControllerSpec::Blocks(cs.type));
  }

  // Vehicles.
  const int n = p.vehicle_size();
  if (n == 0) w.Fail("vehicle", -1, "missing; expected at least one vehicle { id: 1 ... }");
  if (n > kMaxVehicles) w.Fail("vehicle", kMaxVehicles, "expected at most " + std::to_string(kMaxVehicles) + " vehicles, got " + std::to_string(n));
  if ((steps + 1.0) * n > kMaxVehicleSteps) {
    w.Fail("vehicle", -1, "expected (control steps + 1) x vehicles <= " + Lim(kMaxVehicleSteps) + " (the records kept in memory), got " +
                              Num((steps + 1.0) * n) + "; shorten timing.horizon_s");
  }
  std::vector<double> lambda;
  for (int i = 0; i < n; ++i) {
    const auto& v = p.vehicle(i);
    const Where wv = w.Child("vehicle", v, i);
    if (!v.has_id()) wv.FailHere("missing id; expected id: " + std::to_string(i + 1));
    if (v.id() != static_cast<uint32_t>(i + 1)) {
      wv.Fail("id", -1, "expected id " + std::to_string(i + 1) + " (ids run 1..n in file order), got " +
                            std::to_string(v.id()));
    }
    core::VehicleSpec vs;
    vs.id = i + 1;
    vs.p0_m = Vec(wv, "position_m", v.position_m(), kMaxPosition_m);
    vs.v0_mps = Vec(wv, "velocity_mps", v.velocity_mps(), kMaxSpeed_mps);
    if (!(vs.v0_mps.head<2>().norm() > 0.0)) wv.Fail("velocity_mps", -1, "expected a non-zero horizontal speed (fixed wing)");
    if (!v.has_clearance()) wv.Fail("clearance", -1, "missing; expected clearance { x {...} y {...} z {...} }");
    const Where wcl = wv.Child("clearance", v.clearance());
    const config::Signal* axes[3] = {&v.clearance().x(), &v.clearance().y(), &v.clearance().z()};
    const char* names[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) vs.clearance.axis[a] = ToSignal(wcl.Child(names[a], *axes[a]), *axes[a]);
    lambda.push_back(Positive(wv, "lambda", true, v.lambda(), kMaxGain));
    vs.zeta = v.has_zeta() ? Positive(wv, "zeta", true, v.zeta(), kMaxZeta_radps) : default_zeta;
    if (v.has_disturbance()) {
      vs.disturbance = ToDisturbance(wv.Child("disturbance", v.disturbance()), v.disturbance(), vs.id);
    } else {
      vs.disturbance = ToDisturbance(w.Child("disturbance", p.disturbance()), p.disturbance(), vs.id);
    }
    s.vehicles.push_back(vs);
  }

  // Graph.
  std::vector<core::Edge> edges;
  for (int k = 0; k < p.edge_size(); ++k) {
    const auto& e = p.edge(k);
    const Where we = w.Child("edge", e, k);
    for (const char* f : {"a", "b"}) {
      const uint32_t id = std::string(f) == "a" ? e.a() : e.b();
      if (id < 1 || id > static_cast<uint32_t>(n)) {
        we.Fail(f, -1, "expected a vehicle id in 1.." + std::to_string(n) + ", got " + std::to_string(id));
      }
    }
    Positive(we, "weight", true, e.weight(), kMaxGain);
    if (e.a() == e.b()) we.FailHere("edge (" + std::to_string(e.a()) + ", " + std::to_string(e.b()) +
                                  ") is a self loop; expected two different vehicles");
    for (const core::Edge& seen : edges) {
      if ((seen.a == static_cast<int>(e.a()) - 1 && seen.b == static_cast<int>(e.b()) - 1) ||
          (seen.a == static_cast<int>(e.b()) - 1 && seen.b == static_cast<int>(e.a()) - 1)) {
        we.FailHere("edge (" + std::to_string(e.a()) + ", " + std::to_string(e.b()) + ") is listed twice");
      }
    }
    edges.push_back({static_cast<int>(e.a()) - 1, static_cast<int>(e.b()) - 1, e.weight()});
  }
  try {
    s.graph = std::make_shared<core::Graph>(n, edges, lambda);
  } catch (const std::invalid_argument& ex) {
    w.Fail("edge", -1, ex.what());
  }

  // Leader and frame.
  if (!p.has_leader()) w.Fail("leader", -1, "missing; expected leader { paper {} } or another trajectory");
  s.leader = ToLeader(w.Child("leader", p.leader()), p.leader());
  switch (p.frame()) {
    case config::COURSE: s.frame = core::FrameType::kCourse; break;
    case config::WIND: s.frame = core::FrameType::kWind; break;
    case config::BODY: s.frame = core::FrameType::kBody; break;
    default: w.Fail("frame", -1, "missing; expected COURSE, WIND or BODY");
  }
  try {
    s.leader->Evaluate(0.0);
    s.leader->Evaluate(s.timing.horizon_s);
  } catch (const std::invalid_argument& ex) {
    w.Fail("leader", -1, ex.what());
  }

  // Bounds.
  if (p.has_bounds()) {
    const Where wb = w.Child("bounds", p.bounds());
    s.has_bounds = true;
    s.bounds.delta = Vec(wb, "delta_mps2", p.bounds().delta_mps2(), kMaxAccel_mps2);
    s.bounds.delta_dot = Vec(wb, "delta_dot_mps3", p.bounds().delta_dot_mps3(), kMaxGain);
    if ((s.bounds.delta.array() < 0.0).any()) wb.Fail("delta_mps2", -1, "expected bounds >= 0");
    if ((s.bounds.delta_dot.array() < 0.0).any()) wb.Fail("delta_dot_mps3", -1, "expected bounds >= 0");
    s.bounds.omega_radps = Within(wb, "omega_radps", p.bounds().omega_radps(), 0.0, kMaxRate_radps);
    s.epsilon = Positive(wb, "epsilon", p.bounds().has_epsilon(), p.bounds().epsilon(), kMaxGain);
  }
  ToNetwork(w, p, &s);
  if (p.has_sensors()) s.sensors = ToSensors(w.Child("sensors", p.sensors()), p.sensors(), s.timing.control_period_s);
  if (p.has_actuators()) s.actuators = ToActuators(w.Child("actuators", p.actuators()), p.actuators(), s);
  if (p.has_wind()) s.wind = ToWind(w.Child("wind", p.wind()), p.wind(), s);
  return s;
}

}  // namespace

std::string Fnv1aHex(const std::string& bytes) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char b[17];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
  return b;
}

void ParseTextFormat(const std::string& text, const std::string& name, pb::Message* msg,
                     TextFormat::ParseInfoTree* tree) {
  TextFormat::Parser parser;
  Collector errors;
  parser.RecordErrorsTo(&errors);
  if (tree) parser.WriteLocationsTo(tree);
  if (!parser.ParseFromString(text, msg)) {
    throw ScenarioError(name + ":" + (errors.first().empty() ? std::string("1: cannot parse") : errors.first()));
  }
}

LoadedScenario LoadScenarioText(const std::string& text, const std::string& name) {
  LoadedScenario out;
  out.path = name;
  out.text = text;
  out.hash = Fnv1aHex(text);
  TextFormat::ParseInfoTree tree;
  ParseTextFormat(text, name, &out.proto, &tree);
  const Where root(&out.path, &out.proto, &tree, "", 1);
  out.scenario = Convert(out.proto, root);
  return out;
}

LoadedScenario LoadScenarioFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ScenarioError(path + ": is a folder; expected a scenario file (Protobuf text format, *.pbtxt)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return LoadScenarioText(ss.str(), path);
}

void OverrideController(LoadedScenario* s, core::ControllerType type) {
  core::ControllerSpec& c = s->scenario.controller;
  if (!c.Has(type)) {
    throw ScenarioError(s->path + ": controller: --controller " + core::ControllerName(type) +
                        " needs that controller's block in the scenario");
  }
  c.type = type;
}

}  // namespace swarm::engine
