#include "core/sensors.h"

#include <cmath>

namespace swarm::core {

namespace {
enum Sensor { kPosition = 0, kVelocity = 1, kAccel = 2, kBias = 3 };
}  // namespace

bool SensorSpec::perfect() const {
  return position_sigma_m == 0.0 && velocity_sigma_mps == 0.0 && accel_sigma_mps2 == 0.0 &&
         accel_bias_sigma_mps2 == 0.0 && (!has_accel_bias || accel_bias_mps2.isZero()) && interval_steps[0] == 1 &&
         interval_steps[1] == 1 && interval_steps[2] == 1;
}

Sensors::Sensors(const SensorSpec& spec, int vehicle_id, double control_period_s)
    : spec_(spec),
      perfect_(spec.perfect()),
      seed_(SplitMix64(spec.seed ^ SplitMix64(static_cast<uint64_t>(vehicle_id)))),
      period_s_(control_period_s) {
  for (long m : spec_.interval_steps) SWARM_ASSERT(m >= 1);
  bias_ = spec_.has_accel_bias ? spec_.accel_bias_mps2 : Noise(kBias, 0, spec_.accel_bias_sigma_mps2);
}

Vec3 Sensors::Noise(int sensor, long sample, double sigma) const {
  if (sigma == 0.0) return Vec3::Zero();
  Vec3 n;
  for (int axis = 0; axis < 3; ++axis) {
    const uint64_t key = (static_cast<uint64_t>(sample) * 4u + static_cast<uint64_t>(sensor)) * 4u + static_cast<uint64_t>(axis);
    n[axis] = sigma * NormalDraw(seed_, key);
  }
  return n;
}

Measurement Sensors::Sense(long k, const Measurement& truth) {
  if (perfect_) return truth;
  SWARM_ASSERT(k >= 0);
  const Vec3* value[3] = {&truth.p_m, &truth.v_mps, &truth.a_mps2};
  const double sigma[3] = {spec_.position_sigma_m, spec_.velocity_sigma_mps, spec_.accel_sigma_mps2};
  for (int s = 0; s < 3; ++s) {
    const long sample = k / spec_.interval_steps[static_cast<size_t>(s)];
    if (sample == sampled_at_[static_cast<size_t>(s)]) continue;  // held
    SWARM_ASSERT(sample > sampled_at_[static_cast<size_t>(s)]);
    sampled_at_[static_cast<size_t>(s)] = sample;
    fix_step_[static_cast<size_t>(s)] = k;
    held_[static_cast<size_t>(s)] = *value[s] + Noise(s, sample, sigma[s]);
  }
  Measurement m;
  m.v_mps = held_[kVelocity];
  // Dead reckoning from the last position fix with the velocity reading.
  const long since_fix = k - fix_step_[kPosition];
  m.p_m = since_fix == 0 ? held_[kPosition] : Vec3(held_[kPosition] + (since_fix * period_s_) * m.v_mps);
  m.a_mps2 = held_[kAccel] + bias_;
  const PlantState x = StateFromPositionVelocity(m.p_m, m.v_mps);  // Eq. (4) from the measured velocity
  m.speed_mps = x[3];
  m.chi_rad = x[4];
  m.gamma_rad = x[5];
  m.inputs_held = truth.inputs_held;  // the actuators' feedback, not a sensor reading
  return m;
}

}  // namespace swarm::core
