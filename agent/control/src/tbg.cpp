#include "kairos/control/tbg.hpp"

#include <cmath>

namespace kairos::control {

void Tbg::configure(double t0, double tb, double delta, double eps) {
  t0_ = t0;
  tb_ = tb;
  inv_len_ = tb > t0 ? 1.0 / (tb - t0) : 0.0;
  delta_ = delta;
  eps_ = eps;
}

double Tbg::chi(double t) const {
  if (!(tb_ > t0_) || t >= tb_) return 1.0;
  if (t <= t0_) return 0.0;
  const double s = (t - t0_) * inv_len_;
  const double c = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
  return c < 1.0 ? c : 1.0;  // rounding can give 1 + ulp just before t_b
}

double Tbg::chi_dot(double t) const {
  if (!active(t)) return 0.0;
  const double s = (t - t0_) * inv_len_;
  const double one_minus = 1.0 - s;
  return 30.0 * s * s * one_minus * one_minus * inv_len_;
}

double Tbg::rho(double t, double rho0) const {
  if (!active(t)) return 0.0;
  return rho0 * chi_dot(t) / ((1.0 - chi(t)) + delta_);  // (63)
}

double Tbg::solution_ratio(double t) const {
  // Corrected (64): ((1 - chi + delta) / (1 + delta))^(1 + eps).
  return std::pow(((1.0 - chi(t)) + delta_) / (1.0 + delta_), 1.0 + eps_);
}

}  // namespace kairos::control
