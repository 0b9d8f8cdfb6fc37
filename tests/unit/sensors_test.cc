// core::Sensors: perfect sensors are the truth; noise has the standard
// deviation asked for, zero mean, no correlation from one sample to the next
// or across axes; between samples a sensor holds its reading (the position
// is dead-reckoned with the velocity reading); the
// accelerometer bias is constant per vehicle and has the asked spread over
// vehicles; readings depend on (seed, vehicle, sample) only.
#include "core/sensors.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace swarm::core {
namespace {

Measurement Truth(long k) {
  Measurement m;
  const double t = 0.01 * k;
  m.p_m = Vec3(45.0 * t, 20.0 * std::cos(0.1 * t), -100.0 - 2.0 * t);
  m.v_mps = Vec3(45.0, -2.0 * std::sin(0.1 * t), -2.0);
  m.a_mps2 = Vec3(0.0, -0.2 * std::cos(0.1 * t), 0.1);
  const PlantState x = StateFromPositionVelocity(m.p_m, m.v_mps);
  m.speed_mps = x[3];
  m.chi_rad = x[4];
  m.gamma_rad = x[5];
  return m;
}

TEST(SensorsTest, PerfectSensorsReadTheTruthBitForBit) {
  Sensors s(SensorSpec{}, 3, 0.01);
  EXPECT_TRUE(s.perfect());
  for (long k = 0; k < 50; ++k) {
    const Measurement t = Truth(k), r = s.Sense(k, t);
    EXPECT_EQ(r.p_m, t.p_m);
    EXPECT_EQ(r.v_mps, t.v_mps);
    EXPECT_EQ(r.a_mps2, t.a_mps2);
    EXPECT_EQ(r.chi_rad, t.chi_rad);
  }
}

// GIVEN white noise of sigma 0.5 m on position, 0.1 m/s on velocity and
// 0.2 m/s^2 on acceleration WHEN 40000 steps are read THEN per axis the
// sample mean is within 4 standard errors of 0, the standard deviation
// within 3 % of sigma (its standard error is sigma / sqrt(2N) = 0.35 %), and
// the lag-1 and cross-axis correlations within 4 / sqrt(N) = 0.02 of 0.
TEST(SensorsTest, NoiseHasTheAskedSpreadZeroMeanAndNoCorrelation) {
  SensorSpec spec;
  spec.position_sigma_m = 0.5;
  spec.velocity_sigma_mps = 0.1;
  spec.accel_sigma_mps2 = 0.2;
  spec.seed = 7;
  Sensors s(spec, 2, 0.01);
  const long n = 40000;
  std::vector<Vec3> err[3];
  for (long k = 0; k < n; ++k) {
    const Measurement t = Truth(k), r = s.Sense(k, t);
    err[0].push_back(r.p_m - t.p_m);
    err[1].push_back(r.v_mps - t.v_mps);
    err[2].push_back(r.a_mps2 - t.a_mps2);
  }
  const double sigma[3] = {0.5, 0.1, 0.2};
  for (int q = 0; q < 3; ++q) {
    for (int a = 0; a < 3; ++a) {
      SCOPED_TRACE("sensor " + std::to_string(q) + " axis " + std::to_string(a));
      double mean = 0.0, var = 0.0, lag = 0.0, cross = 0.0;
      for (long k = 0; k < n; ++k) mean += err[q][k][a] / n;
      for (long k = 0; k < n; ++k) var += (err[q][k][a] - mean) * (err[q][k][a] - mean) / n;
      for (long k = 1; k < n; ++k) lag += (err[q][k][a] - mean) * (err[q][k - 1][a] - mean) / (n - 1);
      for (long k = 0; k < n; ++k) cross += err[q][k][a] * err[q][k][(a + 1) % 3] / n;
      EXPECT_LT(std::abs(mean), 4.0 * sigma[q] / std::sqrt(n));
      EXPECT_NEAR(std::sqrt(var), sigma[q], 0.03 * sigma[q]);
      EXPECT_LT(std::abs(lag / var), 4.0 / std::sqrt(n));
      EXPECT_LT(std::abs(cross / var), 4.0 / std::sqrt(n));
    }
  }
}

// GIVEN a position sensor sampling every 5 control steps and a velocity
// sensor every 2 WHEN read at every step THEN at a fix the position is the
// truth plus noise, and between fixes it is that fix dead-reckoned with the
// velocity reading (p_fix + v (t - t_fix)); the velocity is held between
// its samples; a sensor read only at the sample steps reads the same; the
// derived angles follow the measured velocity (Eq. 4).
TEST(SensorsTest, BetweenSamplesVelocityIsHeldAndPositionDeadReckoned) {
  SensorSpec spec;
  spec.position_sigma_m = 1.0;
  spec.velocity_sigma_mps = 0.5;
  spec.interval_steps = {5, 2, 1};
  const double period = 0.01;
  Sensors every(spec, 1, period), sparse(spec, 1, period);
  Measurement fix, vel;
  long fix_k = 0;
  for (long k = 0; k < 40; ++k) {
    const Measurement r = every.Sense(k, Truth(k));
    if (k % 2 == 0) {
      vel = r;
      EXPECT_NE(r.v_mps, Truth(k).v_mps);
    } else {
      EXPECT_EQ(r.v_mps, vel.v_mps) << k;  // held
    }
    if (k % 10 == 0) {
      EXPECT_EQ(sparse.Sense(k, Truth(k)).p_m, r.p_m);  // both sensors sample here
    }
    if (k % 5 == 0) {
      fix = r;
      fix_k = k;
      EXPECT_NE(r.p_m, Truth(k).p_m);
    } else {
      EXPECT_EQ(r.p_m, Vec3(fix.p_m + ((k - fix_k) * period) * r.v_mps)) << k;
    }
    const PlantState x = StateFromPositionVelocity(r.p_m, r.v_mps);
    EXPECT_EQ(r.speed_mps, x[3]);
    EXPECT_EQ(r.chi_rad, x[4]);
    EXPECT_EQ(r.gamma_rad, x[5]);
    EXPECT_NE(r.chi_rad, Truth(k).chi_rad);
  }
  // Read again at the same step: the same reading.
  const Measurement again = every.Sense(39, Truth(39));
  EXPECT_EQ(again.p_m, Vec3(fix.p_m + ((39 - fix_k) * period) * again.v_mps));
}

// GIVEN a drawn accelerometer bias of sigma 0.05 m/s^2 WHEN 4000 vehicles are
// made THEN each keeps its bias at every step (noise-free here), and over
// the vehicles the biases have mean within 4 standard errors of 0 and a
// standard deviation within 5 % of 0.05 (12000 draws: standard error
// 0.65 %); the same
// vehicle and seed give the same bias, another seed another one; a given
// bias is used as it is.
TEST(SensorsTest, TheAccelerometerBiasIsConstantPerVehicleWithTheAskedSpread) {
  SensorSpec spec;
  spec.accel_bias_sigma_mps2 = 0.05;
  const int vehicles = 4000;
  double sum = 0.0, sq = 0.0;
  for (int id = 1; id <= vehicles; ++id) {
    Sensors s(spec, id, 0.01);
    const Vec3 b = s.accel_bias_mps2();
    sum += b.x() + b.y() + b.z();
    sq += b.squaredNorm();
    if (id <= 3) {
      for (long k = 0; k < 20; ++k) EXPECT_EQ(s.Sense(k, Truth(k)).a_mps2, Truth(k).a_mps2 + b);
      EXPECT_EQ(Sensors(spec, id, 0.01).accel_bias_mps2(), b);
      SensorSpec other = spec;
      other.seed = 2;
      EXPECT_NE(Sensors(other, id, 0.01).accel_bias_mps2(), b);
    }
  }
  const double m = 3.0 * vehicles;
  EXPECT_LT(std::abs(sum / m), 4.0 * 0.05 / std::sqrt(m));
  EXPECT_NEAR(std::sqrt(sq / m), 0.05, 0.05 * 0.05);
  SensorSpec given;
  given.has_accel_bias = true;
  given.accel_bias_mps2 = Vec3(0.0, 0.01, -0.02);
  Sensors g(given, 9, 0.01);
  EXPECT_FALSE(g.perfect());
  EXPECT_EQ(g.Sense(0, Truth(0)).a_mps2, Truth(0).a_mps2 + given.accel_bias_mps2);
}

TEST(SensorsTest, VehiclesAndSeedsDrawTheirOwnNoise) {
  SensorSpec spec;
  spec.position_sigma_m = 1.0;
  Sensors a(spec, 1, 0.01), a2(spec, 1, 0.01), b(spec, 2, 0.01);
  spec.seed = 99;
  Sensors c(spec, 1, 0.01);
  const Measurement t = Truth(10);
  const Vec3 ra = a.Sense(10, t).p_m;
  EXPECT_EQ(a2.Sense(10, t).p_m, ra);  // the same (seed, vehicle, sample): the same reading
  EXPECT_NE(b.Sense(10, t).p_m, ra);
  EXPECT_NE(c.Sense(10, t).p_m, ra);
}

}  // namespace
}  // namespace swarm::core
