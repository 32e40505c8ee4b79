// An experimental estimator of the motor energy, not part of the public options (docs/simulation.md,
// Throughput: "Energy without feedback on every step").
//
// The exact integral needs ODE's dJointFeedback on every powered hinge at every step (ODE then
// copies each hinge's Jacobian rows and multiplies them by the multipliers: 4-5 % of a step of a
// small worm). With k > 1 a Simulation built on this thread while an EnergySampling scope is alive
// reads the torque of each powered hinge only every k-th step (hinge j at the steps s with
// (s + j) % k == 0) and weights |tau * omega| by k dt. The dynamics are untouched (feedback is
// computed after the solve from a copy of the rows), only energy_j changes.
#pragma once

namespace adam::detail {

/// Steps between torque samples for Simulations constructed on this thread (1 = exact).
int energy_sample_steps();

/// Sets energy_sample_steps() to k (>= 1) for its lifetime on this thread.
class EnergySampling {
 public:
  explicit EnergySampling(int k);
  ~EnergySampling();
  EnergySampling(const EnergySampling&) = delete;
  EnergySampling& operator=(const EnergySampling&) = delete;

 private:
  int m_previous;
};

}  // namespace adam::detail
