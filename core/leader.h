// Virtual leader trajectories (Section 2.2, Eq. 61) and the leader's flight
// angles with their first and second derivatives, which the formation frames
// (Eqs. 16, 2, 17) and their angular velocities (Eq. 22) need.
//
// Frame: NED inertial (z down). The course angle chi = atan2(vy, vx) and the
// flight path angle gamma = atan2(-vz, V_h), V_h = |(vx, vy)| (Eq. 4).
#pragma once

#include <memory>
#include <vector>

#include "core/signal.h"
#include "core/types.h"

namespace swarm::core {

// Translational kinematics of a point: position, velocity, acceleration, jerk.
struct PointKinematics {
  Vec3 p_m = Vec3::Zero();
  Vec3 v_mps = Vec3::Zero();
  Vec3 a_mps2 = Vec3::Zero();
  Vec3 j_mps3 = Vec3::Zero();
};

struct LeaderState {
  double t_s = 0.0;
  PointKinematics k;
  double chi_rad = 0.0, chi_dot_radps = 0.0, chi_ddot_radps2 = 0.0;
  double gamma_rad = 0.0, gamma_dot_radps = 0.0, gamma_ddot_radps2 = 0.0;
  // Roll of the leader's body frame (only R_b uses it; Eq. 17).
  double roll_rad = 0.0, roll_dot_radps = 0.0, roll_ddot_radps2 = 0.0;
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual PointKinematics Evaluate(double t_s) const = 0;
};

// Eq. (61) generalised: x = x0 + vx t, y = A cos(w t), constant flight path
// angle gamma, z(0) = z0. With NED the leader climbs: z' = -V_h tan(gamma)
// (erratum 8). z(t) needs the integral of V_h, which has no elementary form;
// it is computed by Gauss-Legendre quadrature to machine precision, using the
// period of V_h so that the cost of one evaluation does not grow with t.
class PaperTrajectory final : public Trajectory {
 public:
  PaperTrajectory(double x0_m, double vx_mps, double y_amplitude_m, double y_omega_radps,
                  double gamma_rad, double z0_m);
  PointKinematics Evaluate(double t_s) const override;

 private:
  double HorizontalSpeed(double t_s) const;
  double IntegralOfHorizontalSpeed(double t_s) const;  // from 0 to t_s
  double GaussLegendre(double a, double b) const;

  double x0_m_, vx_mps_, ay_m_, wy_radps_, tan_gamma_, z0_m_;
  double period_s_ = 0.0;                // period of V_h (0: V_h constant)
  std::vector<double> panel_integral_;   // cumulative integral at panel ends
  double panel_s_ = 0.0;
};

// Straight line at constant ground speed, course and flight path angle.
class StraightTrajectory final : public Trajectory {
 public:
  StraightTrajectory(const Vec3& p0_m, double speed_mps, double chi_rad, double gamma_rad);
  PointKinematics Evaluate(double t_s) const override;

 private:
  Vec3 p0_m_, v_mps_;
};

// Circle (gamma = 0) or helix around a vertical axis: horizontal speed V_h,
// turn direction +1 (clockwise seen from above in NED, i.e. chi increasing) or -1.
class HelixTrajectory final : public Trajectory {
 public:
  HelixTrajectory(const Vec3& center_m, double radius_m, double horizontal_speed_mps,
                  double gamma_rad, int direction, double phase_rad);
  PointKinematics Evaluate(double t_s) const override;

 private:
  Vec3 center_m_;
  double radius_m_, rate_radps_, climb_rate_mps_, phase_rad_;
};

// Natural cubic spline through timed waypoints, per axis: C2 everywhere.
// Outside [t_first, t_last] it continues along the end tangent (the natural
// end condition has zero second derivative there, so the extension stays C2).
class WaypointTrajectory final : public Trajectory {
 public:
  WaypointTrajectory(std::vector<double> times_s, std::vector<Vec3> points_m);
  PointKinematics Evaluate(double t_s) const override;

 private:
  std::vector<double> t_;
  std::vector<Vec3> p_;
  std::vector<Vec3> m_;  // second derivatives at the knots
};

// The leader: a trajectory plus a roll schedule (for the body frame R_b).
class Leader {
 public:
  Leader(std::shared_ptr<const Trajectory> trajectory, Signal roll_rad = Signal());
  LeaderState Evaluate(double t_s) const;

 private:
  std::shared_ptr<const Trajectory> trajectory_;
  Signal roll_rad_;
};

// A non-virtual leader (Section 2.2, last sentence): the state of a real
// vehicle from its navigation solution (p, v, a; the jerk where known, else
// zero), with flight angles and rates from FlightAngles and roll 0.
LeaderState LeaderStateFromNavigation(double t_s, const Vec3& p_m, const Vec3& v_mps, const Vec3& a_mps2,
                                      const Vec3& j_mps3 = Vec3::Zero());

// Flight angles chi, gamma and their first two derivatives from v, a, j (Eq. 4).
void FlightAngles(const PointKinematics& k, LeaderState* out);

}  // namespace swarm::core
