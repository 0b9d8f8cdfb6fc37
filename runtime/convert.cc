#include "runtime/convert.h"

#include <algorithm>

#include <cmath>

namespace swarm::runtime {
namespace {
bool F(const msg::Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }
}  // namespace

msg::Vec3 ToMsg(const core::Vec3& v) {
  msg::Vec3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

core::Vec3 FromMsg(const msg::Vec3& v) { return core::Vec3(v.x(), v.y(), v.z()); }

msg::LeaderState ToMsg(uint64_t step, const core::LeaderBroadcast& b) {
  msg::LeaderState m;
  m.step(step);
  m.t_s(b.t_s);
  m.p0_m(ToMsg(b.k.p_m));
  m.v0_mps(ToMsg(b.k.v_mps));
  m.a0_mps2(ToMsg(b.k.a_mps2));
  m.chi_rad(b.chi_rad);
  m.gamma_rad(b.gamma_rad);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m.r_r()[3 * r + c] = b.frame.r(r, c);
  }
  m.omega_r_radps(ToMsg(b.frame.omega_radps));
  m.omega_r_dot_radps2(ToMsg(b.frame.omega_dot_radps2));
  return m;
}

core::LeaderBroadcast FromMsg(const msg::LeaderState& m) {
  core::LeaderBroadcast b;
  b.t_s = m.t_s();
  b.k.p_m = FromMsg(m.p0_m());
  b.k.v_mps = FromMsg(m.v0_mps());
  b.k.a_mps2 = FromMsg(m.a0_mps2());
  b.chi_rad = m.chi_rad();
  b.gamma_rad = m.gamma_rad();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) b.frame.r(r, c) = m.r_r()[3 * r + c];
  }
  b.frame.omega_radps = FromMsg(m.omega_r_radps());
  b.frame.omega_dot_radps2 = FromMsg(m.omega_r_dot_radps2());
  return b;
}

msg::VehicleState ToMsg(uint32_t id, uint64_t step, double t_s, const core::Measurement& x) {
  msg::VehicleState m;
  m.id(id);
  m.step(step);
  m.t_s(t_s);
  m.p_m(ToMsg(x.p_m));
  m.v_mps(ToMsg(x.v_mps));
  m.a_mps2(ToMsg(x.a_mps2));
  m.speed_mps(x.speed_mps);
  m.chi_rad(x.chi_rad);
  m.gamma_rad(x.gamma_rad);
  m.held_thrust_minus_drag_per_mass_mps2(x.inputs_held.thrust_minus_drag_per_mass_mps2);
  m.held_load_factor(x.inputs_held.load_factor);
  m.held_bank_rad(x.inputs_held.bank_rad);
  return m;
}

core::Measurement FromMsg(const msg::VehicleState& m) {
  core::Measurement x;
  x.p_m = FromMsg(m.p_m());
  x.v_mps = FromMsg(m.v_mps());
  x.a_mps2 = FromMsg(m.a_mps2());
  x.speed_mps = m.speed_mps();
  x.chi_rad = m.chi_rad();
  x.gamma_rad = m.gamma_rad();
  x.inputs_held = {m.held_thrust_minus_drag_per_mass_mps2(), m.held_load_factor(), m.held_bank_rad()};
  return x;
}

msg::TrackingError ToMsg(uint32_t id, uint64_t step, double t_s, const core::ErrorTriple& e, const core::Vec3& p_m) {
  msg::TrackingError m;
  m.id(id);
  m.step(step);
  m.t_s(t_s);
  m.e_m(ToMsg(e.e));
  m.e_dot_mps(ToMsg(e.e_dot));
  m.e_ddot_mps2(ToMsg(e.e_ddot));
  m.p_m(ToMsg(p_m));
  return m;
}

core::ErrorTriple FromMsg(const msg::TrackingError& m) {
  return core::ErrorTriple{FromMsg(m.e_m()), FromMsg(m.e_dot_mps()), FromMsg(m.e_ddot_mps2())};
}

msg::Command ToMsg(uint32_t id, uint64_t step, double t_s, const core::AircraftInputs& in, const core::Vec3& tau) {
  msg::Command m;
  m.id(id);
  m.step(step);
  m.t_s(t_s);
  m.thrust_minus_drag_per_mass_mps2(in.thrust_minus_drag_per_mass_mps2);
  m.load_factor(in.load_factor);
  m.bank_rad(in.bank_rad);
  m.tau_mps2(ToMsg(tau));
  return m;
}

msg::Command HoldMsg(uint32_t id, uint64_t step, double t_s) {
  msg::Command m;
  m.id(id);
  m.step(step);
  m.t_s(t_s);
  m.holds(true);
  return m;
}

core::AircraftInputs InputsFromMsg(const msg::Command& m) {
  core::AircraftInputs in;
  in.thrust_minus_drag_per_mass_mps2 = m.thrust_minus_drag_per_mass_mps2();
  in.load_factor = m.load_factor();
  in.bank_rad = m.bank_rad();
  return in;
}

bool Finite(const msg::LeaderState& m) {
  for (double v : m.r_r()) {
    if (!std::isfinite(v)) return false;
  }
  return std::isfinite(m.t_s()) && F(m.p0_m()) && F(m.v0_mps()) && F(m.a0_mps2()) && std::isfinite(m.chi_rad()) &&
         std::isfinite(m.gamma_rad()) && F(m.omega_r_radps()) && F(m.omega_r_dot_radps2());
}
bool Finite(const msg::VehicleState& m) {
  return std::isfinite(m.t_s()) && F(m.p_m()) && F(m.v_mps()) && F(m.a_mps2()) && std::isfinite(m.speed_mps()) &&
         std::isfinite(m.chi_rad()) && std::isfinite(m.gamma_rad()) && F(m.b_wind_mps2()) &&
         std::isfinite(m.held_thrust_minus_drag_per_mass_mps2()) && std::isfinite(m.held_load_factor()) &&
         std::isfinite(m.held_bank_rad());
}
bool Finite(const msg::TrackingError& m) {
  return std::isfinite(m.t_s()) && F(m.e_m()) && F(m.e_dot_mps()) && F(m.e_ddot_mps2()) && F(m.p_m());
}
bool Finite(const msg::Command& m) {
  return std::isfinite(m.t_s()) && std::isfinite(m.thrust_minus_drag_per_mass_mps2()) &&
         std::isfinite(m.load_factor()) && std::isfinite(m.bank_rad()) && F(m.tau_mps2());
}
bool Finite(const msg::Telemetry& m) {
#define SWARM_SIGNAL_FINITE(member, column, unit, meaning) &&F(m.member())
  return std::isfinite(m.t_s()) SWARM_RECORDED_SIGNALS(SWARM_SIGNAL_FINITE);
#undef SWARM_SIGNAL_FINITE
}

engine::VehicleSample SampleOf(const msg::Telemetry& m) {
  engine::VehicleSample v;
#define SWARM_SIGNAL_FROM_MSG(member, column, unit, meaning) v.member = FromMsg(m.member());
  SWARM_RECORDED_SIGNALS(SWARM_SIGNAL_FROM_MSG)
#undef SWARM_SIGNAL_FROM_MSG
  return v;
}

void SetSignals(const engine::VehicleSample& v, msg::Telemetry* m) {
#define SWARM_SIGNAL_TO_MSG(member, column, unit, meaning) m->member(ToMsg(v.member));
  SWARM_RECORDED_SIGNALS(SWARM_SIGNAL_TO_MSG)
#undef SWARM_SIGNAL_TO_MSG
}

engine::VehicleLinks LinksOf(const msg::Telemetry& m, const std::vector<uint32_t>& neighbours) {
  engine::VehicleLinks l;
  const auto& mask = m.dropped_mask();
  for (size_t k = 0; k < neighbours.size() && k / 64 < mask.size(); ++k) {
    if ((mask[k / 64] >> (k % 64)) & 1u) l.dropped.push_back(neighbours[k]);
  }
  l.leader_age_steps = m.leader_age_steps();
  l.delivered = m.messages_delivered();
  l.lost = m.messages_lost();
  l.late = m.messages_late();
  return l;
}

void SetLinks(const engine::VehicleLinks& l, const std::vector<uint32_t>& neighbours, msg::Telemetry* m) {
  std::vector<uint64_t> mask;
  for (uint32_t id : l.dropped) {
    const auto it = std::find(neighbours.begin(), neighbours.end(), id);
    SWARM_ASSERT(it != neighbours.end());
    const size_t k = static_cast<size_t>(it - neighbours.begin());
    SWARM_ASSERT(k < 256);
    if (mask.size() <= k / 64) mask.resize(k / 64 + 1, 0);
    mask[k / 64] |= uint64_t{1} << (k % 64);
  }
  m->dropped_mask(mask);
  m->leader_age_steps(l.leader_age_steps);
  m->messages_delivered(l.delivered);
  m->messages_lost(l.lost);
  m->messages_late(l.late);
}

}  // namespace swarm::runtime
