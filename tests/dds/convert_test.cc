// runtime/convert: topic types <-> core types. The DDS run equals the
// in-process engine only if every double crosses bit for bit, and a sample
// with any non-finite field must be recognised as invalid.
#include "runtime/convert.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "core/leader.h"

namespace swarm::runtime {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

core::LeaderState PaperLeaderAt(double t) {
  core::Leader leader(std::make_shared<core::PaperTrajectory>(80, 45, 20, 0.1, 0.087266462599716474, -100),
                      core::Signal(0.1, 0.0, {{0.2, 0.3, 0.4}}));
  return leader.Evaluate(t);
}

void ExpectSame(const core::Vec3& a, const core::Vec3& b) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a[i], b[i]);  // bit-exact, not near
}

TEST(ConvertTest, LeaderBroadcastRoundTripIsExact) {
  for (core::FrameType f : {core::FrameType::kCourse, core::FrameType::kWind, core::FrameType::kBody}) {
    // GIVEN a broadcast with non-trivial frame kinematics
    const core::LeaderBroadcast b = core::MakeBroadcast(PaperLeaderAt(12.34), f);
    // WHEN it crosses the topic type and back
    const msg::LeaderState m = ToMsg(77, b);
    const core::LeaderBroadcast back = FromMsg(m);
    // THEN every value the agents use is identical
    EXPECT_EQ(m.step(), 77u);
    EXPECT_EQ(back.t_s, b.t_s);
    ExpectSame(back.k.p_m, b.k.p_m);
    ExpectSame(back.k.v_mps, b.k.v_mps);
    ExpectSame(back.k.a_mps2, b.k.a_mps2);
    EXPECT_EQ(back.chi_rad, b.chi_rad);
    EXPECT_EQ(back.gamma_rad, b.gamma_rad);
    EXPECT_TRUE((back.frame.r.array() == b.frame.r.array()).all());
    ExpectSame(back.frame.omega_radps, b.frame.omega_radps);
    ExpectSame(back.frame.omega_dot_radps2, b.frame.omega_dot_radps2);
    EXPECT_TRUE(Finite(m));
  }
}

TEST(ConvertTest, StateErrorAndCommandRoundTripsAreExact) {
  core::Measurement x;
  x.p_m = core::Vec3(1.0 / 3, -2.0 / 7, -100.125);
  x.v_mps = core::Vec3(45.1, 0.1 / 3, -3.3);
  x.a_mps2 = core::Vec3(1e-17, -0.25, 9.80665 / 3);
  x.speed_mps = x.v_mps.norm();
  x.chi_rad = 0.7;
  x.gamma_rad = -0.05;
  const msg::VehicleState sm = ToMsg(3, 5, 0.05, x);
  const core::Measurement xb = FromMsg(sm);
  EXPECT_EQ(sm.id(), 3u);
  ExpectSame(xb.p_m, x.p_m);
  ExpectSame(xb.v_mps, x.v_mps);
  ExpectSame(xb.a_mps2, x.a_mps2);
  EXPECT_EQ(xb.speed_mps, x.speed_mps);
  EXPECT_EQ(xb.chi_rad, x.chi_rad);
  EXPECT_EQ(xb.gamma_rad, x.gamma_rad);

  const core::ErrorTriple e{core::Vec3(0.1, 0.2, 0.3) / 3, core::Vec3(-1, 2, -3) / 7, core::Vec3(5, 6, 7) / 11};
  const msg::TrackingError em = ToMsg(2, 9, 0.09, e, core::Vec3(1, 2, 3) / 7);
  const core::ErrorTriple eb = FromMsg(em);
  ExpectSame(FromMsg(em.p_m()), core::Vec3(1, 2, 3) / 7);
  ExpectSame(eb.e, e.e);
  ExpectSame(eb.e_dot, e.e_dot);
  ExpectSame(eb.e_ddot, e.e_ddot);

  core::AircraftInputs in;
  in.thrust_minus_drag_per_mass_mps2 = 0.1 / 3;
  in.load_factor = 1.0 + 1e-12;
  in.bank_rad = -0.3;
  const core::AircraftInputs ib = InputsFromMsg(ToMsg(1, 2, 0.02, in, core::Vec3(1, 2, 3)));
  EXPECT_EQ(ib.thrust_minus_drag_per_mass_mps2, in.thrust_minus_drag_per_mass_mps2);
  EXPECT_EQ(ib.load_factor, in.load_factor);
  EXPECT_EQ(ib.bank_rad, in.bank_rad);
}

// Sets one double field of a message to v.
template <class M>
using Poke = std::function<void(M&, double)>;

template <class M>
void ExpectEveryFieldChecked(const M& valid, const std::vector<Poke<M>>& pokes) {
  ASSERT_TRUE(Finite(valid));
  for (size_t k = 0; k < pokes.size(); ++k) {
    for (double bad : {kNan, kInf, -kInf}) {
      M m = valid;
      pokes[k](m, bad);
      EXPECT_FALSE(Finite(m)) << "field #" << k << " = " << bad << " passed the check";
    }
  }
}

template <class M>
void AddVec(std::vector<Poke<M>>* p, msg::Vec3& (M::*field)()) {
  p->push_back([field](M& m, double v) { (m.*field)().x(v); });
  p->push_back([field](M& m, double v) { (m.*field)().y(v); });
  p->push_back([field](M& m, double v) { (m.*field)().z(v); });
}

TEST(ConvertTest, NonFiniteFieldsAreRejected) {
  {
    const msg::LeaderState valid = ToMsg(1, core::MakeBroadcast(PaperLeaderAt(3.0), core::FrameType::kWind));
    std::vector<Poke<msg::LeaderState>> p{[](msg::LeaderState& m, double v) { m.t_s(v); },
                                          [](msg::LeaderState& m, double v) { m.chi_rad(v); },
                                          [](msg::LeaderState& m, double v) { m.gamma_rad(v); }};
    for (int i = 0; i < 9; ++i) p.push_back([i](msg::LeaderState& m, double v) { m.r_r()[i] = v; });
    AddVec(&p, &msg::LeaderState::p0_m);
    AddVec(&p, &msg::LeaderState::v0_mps);
    AddVec(&p, &msg::LeaderState::a0_mps2);
    AddVec(&p, &msg::LeaderState::omega_r_radps);
    AddVec(&p, &msg::LeaderState::omega_r_dot_radps2);
    ExpectEveryFieldChecked(valid, p);
  }
  {
    core::Measurement x;
    x.v_mps = core::Vec3(45, 0, 0);
    x.speed_mps = 45;
    const msg::VehicleState valid = ToMsg(1, 0, 0.0, x);
    std::vector<Poke<msg::VehicleState>> p{[](msg::VehicleState& m, double v) { m.t_s(v); },
                                           [](msg::VehicleState& m, double v) { m.speed_mps(v); },
                                           [](msg::VehicleState& m, double v) { m.chi_rad(v); },
                                           [](msg::VehicleState& m, double v) { m.gamma_rad(v); }};
    AddVec(&p, &msg::VehicleState::p_m);
    AddVec(&p, &msg::VehicleState::v_mps);
    AddVec(&p, &msg::VehicleState::a_mps2);
    ExpectEveryFieldChecked(valid, p);
  }
  {
    const msg::TrackingError valid = ToMsg(1, 0, 0.0, core::ErrorTriple{}, core::Vec3::Zero());
    std::vector<Poke<msg::TrackingError>> p{[](msg::TrackingError& m, double v) { m.t_s(v); }};
    AddVec(&p, &msg::TrackingError::e_m);
    AddVec(&p, &msg::TrackingError::p_m);
    AddVec(&p, &msg::TrackingError::e_dot_mps);
    AddVec(&p, &msg::TrackingError::e_ddot_mps2);
    ExpectEveryFieldChecked(valid, p);
  }
  {
    const msg::Command valid = ToMsg(1, 0, 0.0, core::AircraftInputs{}, core::Vec3::Zero());
    std::vector<Poke<msg::Command>> p{
        [](msg::Command& m, double v) { m.t_s(v); },
        [](msg::Command& m, double v) { m.thrust_minus_drag_per_mass_mps2(v); },
        [](msg::Command& m, double v) { m.load_factor(v); }, [](msg::Command& m, double v) { m.bank_rad(v); }};
    AddVec(&p, &msg::Command::tau_mps2);
    ExpectEveryFieldChecked(valid, p);
  }
  {
    msg::Telemetry valid;
    std::vector<Poke<msg::Telemetry>> p{[](msg::Telemetry& m, double v) { m.t_s(v); }};
#define SWARM_SIGNAL_POKE(member, column, unit, meaning) AddVec(&p, &msg::Telemetry::member);
    SWARM_RECORDED_SIGNALS(SWARM_SIGNAL_POKE)
#undef SWARM_SIGNAL_POKE
    ExpectEveryFieldChecked(valid, p);
  }
}

TEST(ConvertTest, TelemetrySignalsGoToTheirOwnFields) {
  // GIVEN a sample whose signals all differ WHEN set into a Telemetry sample
  engine::VehicleSample v;
  for (size_t k = 0; k < engine::kSignalCount; ++k) engine::SignalOf(v, k) = core::Vec3(k + 0.5, -double(k), 7.0 * k);
  msg::Telemetry m;
  SetSignals(v, &m);
  // THEN the named fields hold their signals AND they read back the same
  EXPECT_EQ(m.p_m().x(), 0.5);
  EXPECT_EQ(m.tau_f_mps2().x(), engine::Index(engine::SignalId::tau_f_mps2) + 0.5);
  EXPECT_EQ(m.u_mps2().z(), 7.0 * engine::Index(engine::SignalId::u_mps2));
  const engine::VehicleSample back = SampleOf(m);
  for (size_t k = 0; k < engine::kSignalCount; ++k) {
    EXPECT_EQ(engine::SignalOf(back, k), engine::SignalOf(v, k)) << engine::kSignals[k].member;
  }
}

}  // namespace
}  // namespace swarm::runtime
