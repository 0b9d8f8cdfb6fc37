// Nonlinear point-mass aircraft (Section 2.1), integrated with fixed-step RK4.
//
// State x = [p_x p_y p_z V chi gamma] (NED position, ground speed, course and
// flight path angles). With the convention of nldi.h and Eq. (9):
//   p'     = V [cos(gamma) cos(chi), cos(gamma) sin(chi), -sin(gamma)]   (Eq. 1)
//   V'     = Gamma_x + b_x - g sin(gamma)
//   chi'   = (Gamma_y + b_y) / (V cos(gamma))
//   gamma' = -(Gamma_z + b_z + g cos(gamma)) / V
// which is Eq. (5) with L cos(phi) / m = -Gamma_z and the disturbance signs of
// Eq. (9) (erratum 2). The aircraft inputs (T-D)/m, n, phi are held constant
// over each control period; b(t) varies continuously.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "core/disturbance.h"
#include "core/nldi.h"
#include "core/types.h"
#include "core/wind_field.h"

namespace swarm::core {

using PlantState = Eigen::Matrix<double, 6, 1>;

// What the vehicle's sensors report (GPS/INS position and velocity, and the
// kinematic acceleration p'' in NED, i.e. the accelerometer's specific force
// with gravity added back).
struct Measurement {
  Vec3 p_m = Vec3::Zero();
  Vec3 v_mps = Vec3::Zero();
  Vec3 a_mps2 = Vec3::Zero();
  double speed_mps = 0.0;
  double chi_rad = 0.0;
  double gamma_rad = 0.0;
  // The inputs the vehicle held while measured (its actuators' feedback, not
  // a sensor reading: Sensors pass it on as it is). The actuator rate limits
  // start from it (core::Agent::Control), in the engine and in an agent
  // process alike, so that an agent started again mid-run starts from what
  // the plant flies, not from trim.
  AircraftInputs inputs_held;
};

PlantState StateFromPositionVelocity(const Vec3& p_m, const Vec3& v_mps);
Mat3 WindFrame(const PlantState& x);  // R_i of Eq. (2)

// In the wind, the least airspeed of the model's domain: below it the
// air-relative frame R_a turns over within a physics step (a vehicle
// decelerating in a tailwind flies backwards through the air).
inline constexpr double kMinAirspeed_mps = 1.0;

class PointMassPlant {
 public:
  // wind: the wind fixed in NED (core/wind_field.h); null: still air,
  // Eq. (9) as the paper writes it.
  explicit PointMassPlant(std::shared_ptr<const Disturbance> disturbance,
                          std::shared_ptr<const WindField> wind = nullptr);

  PlantState Derivative(double t_s, const PlantState& x, const Vec3& gamma) const;
  // Advances by `steps` RK4 steps of h_s with the inputs held. Returns false
  // (and leaves x as it was at the failing step) if the state leaves the
  // model's domain: non-finite, V <= 0 or |gamma| >= pi/2, or in the wind
  // an airspeed below kMinAirspeed_mps.
  bool Advance(double t_s, double h_s, int steps, const AircraftInputs& inputs, PlantState* x) const;
  // Sensors at time t with the inputs currently held.
  Measurement Measure(double t_s, const PlantState& x, const AircraftInputs& inputs) const;
  // Inputs for unaccelerated flight along the current velocity (ignoring b):
  // the command held before the first control update.
  static AircraftInputs TrimInputs(const PlantState& x);

  static bool InDomain(const PlantState& x);
  // The airspeed |v - w| at x (the ground speed in still air).
  double Airspeed(const PlantState& x) const;

 private:
  static PlantState DerivativeWith(const PlantState& x, const Vec3& gamma, const Vec3& b);
  // v - w (NED), with a wind.
  Vec3 AirVelocity(const PlantState& x) const;
  // p'' (NED) in the wind: Eq. (9) with the air-relative frame and the gusts.
  Vec3 AccelerationInWind(const PlantState& x, const Vec3& gamma, const Vec3& b) const;
  PlantState DerivativeIn(const PlantState& x, const Vec3& gamma, const Vec3& b) const;
  std::shared_ptr<const Disturbance> disturbance_;
  std::shared_ptr<const WindField> wind_;  // null: still air
};

}  // namespace swarm::core
