// A scalar time signal f(t) = offset + rate * t + sum_k A_k sin(w_k t + phi_k),
// with analytic first and second derivatives. Used for formation clearances
// (Eq. 62 is a constant plus one sinusoid per axis) and for the leader's roll.
#pragma once

#include <vector>

namespace swarm::core {

struct Sinusoid {
  double amplitude = 0.0;
  double omega_radps = 0.0;
  double phase_rad = 0.0;
};

struct SignalValue {
  double f = 0.0;
  double f_dot = 0.0;
  double f_ddot = 0.0;
};

class Signal {
 public:
  Signal() = default;
  explicit Signal(double offset, double rate = 0.0, std::vector<Sinusoid> sinusoids = {})
      : offset_(offset), rate_(rate), sinusoids_(std::move(sinusoids)) {}

  SignalValue Evaluate(double t_s) const;

  double offset() const { return offset_; }
  double rate() const { return rate_; }
  const std::vector<Sinusoid>& sinusoids() const { return sinusoids_; }

 private:
  double offset_ = 0.0;
  double rate_ = 0.0;
  std::vector<Sinusoid> sinusoids_;
};

}  // namespace swarm::core
