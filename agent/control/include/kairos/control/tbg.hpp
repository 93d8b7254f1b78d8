// Time base generator (TBG), paper section IV, eqs (62)-(64).
//
//   z'   = -rho(t) z                                   (62)
//   rho  = rho0 chi' / ((1 - chi) + delta)             (63)
//   chi(t): C^2 from 0 at t0 to 1 at t_b, chi'(t0) = chi'(t_b) = 0
//
// chi is the quintic smoothstep chi = 10 s^3 - 15 s^4 + 6 s^5,
// s = (t - t0) / (t_b - t0) (also chi''(t0) = chi''(t_b) = 0), a polynomial,
// so no transcendental function is evaluated per step.
//
// DEPARTURE / CORRECTION of (64): with rho0 = 1 + eps the exact solution of
// (62) is z(t) = z(t0) ((1 - chi + delta) / (1 + delta))^(1 + eps); the paper
// drops the normalisation (1 + delta)^-(1 + eps). Hence
// z(t_b) / z(t0) = (delta / (1 + delta))^(1 + eps). Also rho(t_b) = 0 (chi'
// vanishes there), not > 0 as the paper states; after t_b the caller uses its
// constant gain again (alpha, alpha_bar).
//
// Convention of agent/control: see kairos/core/state.hpp (Hamilton, scalar
// first, q body -> world, omega in body frame, ENU/FLU).
#pragma once

namespace kairos::control {

class Tbg {
 public:
  Tbg() = default;
  /// Window [t0, t_b]; delta in (0, 1), eps >= 0 (see (63)).
  Tbg(double t0, double tb, double delta, double eps) { configure(t0, tb, delta, eps); }
  void configure(double t0, double tb, double delta, double eps);

  /// True while t0 <= t < t_b (an empty window, t_b <= t0, is never active).
  bool active(double t) const { return tb_ > t0_ && t >= t0_ && t < tb_; }
  /// chi(t): 0 before t0, 1 after t_b.
  double chi(double t) const;
  /// d chi / dt [1/s]: 0 outside the window.
  double chi_dot(double t) const;
  /// rho(t) of (63) [1/s] for a given rho0 (0 outside the window).
  double rho(double t, double rho0) const;
  /// Exact solution ratio z(t)/z(t0) of (62) with rho0 = 1 + eps (corrected (64)).
  double solution_ratio(double t) const;

  double t0() const { return t0_; }
  double tb() const { return tb_; }
  double delta() const { return delta_; }
  double epsilon() const { return eps_; }

 private:
  double t0_ = 0.0, tb_ = 0.0, inv_len_ = 0.0;
  double delta_ = 1e-3, eps_ = 0.1;
};

}  // namespace kairos::control
