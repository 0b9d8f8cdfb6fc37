// Tracking, synchronization and coupled errors (Section 2.4) and the sliding
// surfaces, computed per agent from its own data and its neighbours' only.
#pragma once

#include <vector>

#include "core/formation.h"
#include "core/types.h"

namespace swarm::core {

// e, e', e'' of one vehicle (Eq. 26 and its derivatives). e'' uses the
// measured acceleration (erratum 7).
struct ErrorTriple {
  Vec3 e = Vec3::Zero();
  Vec3 e_dot = Vec3::Zero();
  Vec3 e_ddot = Vec3::Zero();
};

ErrorTriple TrackingError(const Vec3& p_m, const Vec3& v_mps, const Vec3& a_mps2, const Desired& d);

struct NeighbourError {
  double weight = 0.0;  // a_ij
  ErrorTriple error;    // e_j, e_j', e_j''
};

// Eq. (28): e^c_i = lambda_i e_i + sum_j a_ij (e_i - e_j), and its derivatives.
// (Eq. 30 prints e_j - e_i; Eqs. 28 and 46 with H = Lambda + L fix the sign used here.)
ErrorTriple CoupledError(double lambda, const ErrorTriple& own,
                         const std::vector<NeighbourError>& neighbours);

// Eq. (31): s = e^c'' + k_d e^c' + k_p e^c.
Vec3 SecondOrderSurface(const ErrorTriple& coupled, double kp, double kd);
// Erratum 10 (baseline): s = e^c' + lambda_s e^c.
Vec3 FirstOrderSurface(const ErrorTriple& coupled, double slope);

// sign() with sign(0) = 0 (erratum 5).
inline double Sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

}  // namespace swarm::core
