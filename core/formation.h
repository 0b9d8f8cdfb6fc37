// Formation frames and desired positions (Section 2.2).
//
// The clearance p~^r_i(t) is given in a leader-related frame r; R_r rotates
// from r to NED. omega_r is r's angular velocity relative to NED, expressed in
// r, so that d/dt R_r = R_r [omega_r]x; that is the convention of Eq. (22).
#pragma once

#include <array>
#include <vector>

#include "core/leader.h"
#include "core/signal.h"
#include "core/types.h"

namespace swarm::core {

enum class FrameType {
  kCourse,  // R_chi, Eq. (16): horizontal projection of the leader's path
  kWind,    // R_0, Eq. (2): the leader's wind frame
  kBody,    // R_b, Eq. (17): leader's Euler angles psi = chi, theta = gamma, phi = roll
};

struct FrameKinematics {
  Mat3 r = Mat3::Identity();     // R_r: frame r -> NED
  Vec3 omega_radps = Vec3::Zero();       // omega_r, in r
  Vec3 omega_dot_radps2 = Vec3::Zero();  // its time derivative, in r
};

// R_i of Eq. (2) from course and flight path angles.
Mat3 WindToNed(double chi_rad, double gamma_rad);

// R_r and omega_r, omega_r' (Eq. 22) for the chosen frame.
FrameKinematics Frame(FrameType type, const LeaderState& leader);

// A time-varying clearance: one Signal per axis of frame r (Eq. 62).
struct Clearance {
  std::array<Signal, 3> axis;
  // p~^r and its first two derivatives.
  void Evaluate(double t_s, Vec3* p, Vec3* p_dot, Vec3* p_ddot) const;
};

struct Desired {
  Vec3 p_m = Vec3::Zero();
  Vec3 v_mps = Vec3::Zero();
  Vec3 a_mps2 = Vec3::Zero();
};

// Eqs. (14)-(21): p^d = p0 + R_r p~^r and its derivatives, Coriolis terms included.
Desired DesiredState(const PointKinematics& leader, const FrameKinematics& frame,
                     const Clearance& clearance, double t_s);

}  // namespace swarm::core
