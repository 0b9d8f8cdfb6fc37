// Classic fixed-step fourth-order Runge-Kutta ("ode4", Section 4).
#pragma once

namespace swarm::core {

// One step of x' = f(t, x) from (t, x) with step h.
template <class State, class Derivative>
State Rk4Step(const State& x, double t, double h, const Derivative& f) {
  const State k1 = f(t, x);
  const State k2 = f(t + 0.5 * h, State(x + (0.5 * h) * k1));
  const State k3 = f(t + 0.5 * h, State(x + (0.5 * h) * k2));
  const State k4 = f(t + h, State(x + h * k3));
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace swarm::core
