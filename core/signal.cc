#include "core/signal.h"

#include <cmath>

namespace swarm::core {

SignalValue Signal::Evaluate(double t_s) const {
  SignalValue v;
  v.f = offset_ + rate_ * t_s;
  v.f_dot = rate_;
  for (const Sinusoid& s : sinusoids_) {
    const double arg = s.omega_radps * t_s + s.phase_rad;
    const double sn = std::sin(arg);
    const double cs = std::cos(arg);
    v.f += s.amplitude * sn;
    v.f_dot += s.amplitude * s.omega_radps * cs;
    v.f_ddot -= s.amplitude * s.omega_radps * s.omega_radps * sn;
  }
  return v;
}

}  // namespace swarm::core
