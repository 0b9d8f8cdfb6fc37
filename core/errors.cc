#include "core/errors.h"

namespace swarm::core {

ErrorTriple TrackingError(const Vec3& p_m, const Vec3& v_mps, const Vec3& a_mps2, const Desired& d) {
  return ErrorTriple{p_m - d.p_m, v_mps - d.v_mps, a_mps2 - d.a_mps2};
}

ErrorTriple CoupledError(double lambda, const ErrorTriple& own,
                         const std::vector<NeighbourError>& neighbours) {
  ErrorTriple c{lambda * own.e, lambda * own.e_dot, lambda * own.e_ddot};
  for (const NeighbourError& n : neighbours) {
    c.e += n.weight * (own.e - n.error.e);  // Eq. (27): Delta e_ij = e_i - e_j
    c.e_dot += n.weight * (own.e_dot - n.error.e_dot);
    c.e_ddot += n.weight * (own.e_ddot - n.error.e_ddot);
  }
  return c;
}

Vec3 SecondOrderSurface(const ErrorTriple& c, double kp, double kd) {
  return c.e_ddot + kd * c.e_dot + kp * c.e;
}

Vec3 FirstOrderSurface(const ErrorTriple& c, double slope) { return c.e_dot + slope * c.e; }

}  // namespace swarm::core
