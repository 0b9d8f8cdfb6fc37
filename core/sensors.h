// The vehicle's own sensors (beyond the paper, which measures perfectly):
// what its controller reads of its position, velocity and acceleration.
// Each sensor samples at its own interval (a whole number of control
// periods; by default every control step): the reading is the true value
// at the sample step plus white Gaussian noise. Between samples velocity and
// acceleration are held, and the position is dead-reckoned from its last fix
// with the velocity reading (p_fix + v (t - t_fix), as an autopilot does
// between GNSS fixes: a held position would lag 4.5 m at 45 m/s and 10 Hz).
// The accelerometer adds a constant bias per vehicle and axis (drawn once,
// or given). Speed, course and flight-path angle are
// derived from the measured velocity (Eq. 4), as a GNSS receiver does.
//
// Every draw is counter-based (core::NormalDraw of the seed, the vehicle,
// the sensor, the axis and the sample index): the same reading whatever
// the order of calls, in the in-process engine and in an agent process.
#pragma once

#include <array>
#include <cstdint>

#include "core/plant.h"
#include "core/types.h"

namespace swarm::core {

struct SensorSpec {
  double position_sigma_m = 0.0;       // per NED axis
  double velocity_sigma_mps = 0.0;     // per NED axis
  double accel_sigma_mps2 = 0.0;       // per NED axis
  double accel_bias_sigma_mps2 = 0.0;  // the drawn bias's standard deviation, per axis
  bool has_accel_bias = false;         // accel_bias_mps2 given: the same for every vehicle, not drawn
  Vec3 accel_bias_mps2 = Vec3::Zero();
  // Sample intervals in control steps (>= 1): position, velocity, acceleration.
  std::array<long, 3> interval_steps{1, 1, 1};
  uint64_t seed = 1;
  // Perfect sensors (the paper): every reading is the true value, at once.
  bool perfect() const;
};

class Sensors {
 public:
  Sensors(const SensorSpec& spec, int vehicle_id, double control_period_s);

  // The reading at control step k (k never decreases between calls; the
  // same k again gives the same reading) from the true measurement at k.
  // A sensor whose sample step was never seen (real time skips steps)
  // samples at k instead.
  Measurement Sense(long k, const Measurement& truth);

  bool perfect() const { return perfect_; }
  const Vec3& accel_bias_mps2() const { return bias_; }

 private:
  SensorSpec spec_;
  bool perfect_;
  uint64_t seed_;  // of this vehicle
  double period_s_;
  Vec3 bias_ = Vec3::Zero();
  std::array<long, 3> sampled_at_{-1, -1, -1};  // sample index of the reading held
  std::array<long, 3> fix_step_{-1, -1, -1};    // the step it was taken at
  std::array<Vec3, 3> held_{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  Vec3 Noise(int sensor, long sample, double sigma) const;
};

}  // namespace swarm::core
