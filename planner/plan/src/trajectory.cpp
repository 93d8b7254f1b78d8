#include "kairos/plan/trajectory.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace kairos::plan {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;

// Angle profile th(t) with its first three derivatives.
struct Angle {
  double th, dth, ddth, dddth;
};

// Quintic smoothstep w(x) = 10x^3 - 15x^4 + 6x^5 on [0, 1] and its integral
// W(x) = 2.5x^4 - 3x^5 + x^6 and derivative w'(x) = 30x^2 (1 - x)^2.
double smooth(double x) { return x * x * x * (10.0 + x * (-15.0 + 6.0 * x)); }
double smooth_int(double x) { return x * x * x * x * (2.5 + x * (-3.0 + x)); }
double smooth_der(double x) { return 30.0 * x * x * (1.0 - x) * (1.0 - x); }
double smooth_der2(double x) { return 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x); }

Angle angle(const OrbitSpec& o, double t) {
  const double tau = t - o.t_ref_s;
  if (o.turns <= 0.0) return {o.phase0_rad + o.rate_radps * tau, o.rate_radps, 0.0, 0.0};
  if (tau <= 0.0 || o.rate_radps == 0.0) return {o.phase0_rad, 0.0, 0.0, 0.0};
  const double W = o.rate_radps;
  const double total = kTwoPi * o.turns;
  const double Tr = o.ramp_s;
  // Angle covered by one ramp: W Tr / 2. Hold time fills the rest.
  const double hold = std::fabs(total / W) - Tr;
  if (Tr > 0.0 && tau < Tr) {
    const double x = tau / Tr;
    return {o.phase0_rad + W * Tr * smooth_int(x), W * smooth(x), W * smooth_der(x) / Tr, W * smooth_der2(x) / (Tr * Tr)};
  }
  const double after_up = Tr > 0.0 ? W * Tr * 0.5 : 0.0;
  if (tau < Tr + hold) return {o.phase0_rad + after_up + W * (tau - Tr), W, 0.0, 0.0};
  const double td = tau - Tr - hold;
  if (Tr > 0.0 && td < Tr) {
    const double x = td / Tr;
    // Ramp down: rate W (1 - w(x)); angle W (x Tr - Tr W(x)).
    return {o.phase0_rad + after_up + W * hold + W * Tr * (x - smooth_int(x)), W * (1.0 - smooth(x)),
            -W * smooth_der(x) / Tr, -W * smooth_der2(x) / (Tr * Tr)};
  }
  return {o.phase0_rad + (W > 0 ? total : -total), 0.0, 0.0, 0.0};
}
}  // namespace

OrbitSpec hold_at(const Eigen::Vector3d& p_w) {
  OrbitSpec o;
  o.center_w = p_w;
  return o;
}

RefSample sample(const OrbitSpec& o, double t) {
  const Angle a = angle(o, t);
  const double tau = t - o.t_ref_s;
  const double r = o.radius_m + o.radius_rate_mps * tau;
  const double c = std::cos(a.th), s = std::sin(a.th);
  const Eigen::Vector3d e_r = c * o.axis_a_w + s * o.axis_b_w;   // radial
  const Eigen::Vector3d e_t = -s * o.axis_a_w + c * o.axis_b_w;  // tangential
  const Eigen::Vector3d n = o.axis_a_w.cross(o.axis_b_w);
  RefSample out;
  out.p_w = o.center_w + r * e_r + o.climb_mps * tau * n;
  out.v_w = o.radius_rate_mps * e_r + r * a.dth * e_t + o.climb_mps * n;
  out.a_w = (2.0 * o.radius_rate_mps * a.dth + r * a.ddth) * e_t - r * a.dth * a.dth * e_r;
  // d/dt of a_w with e_r' = th' e_t, e_t' = -th' e_r, r' = radius_rate, r'' = 0.
  const double rr = o.radius_rate_mps;
  out.j_w = (3.0 * rr * a.ddth + r * a.dddth - r * a.dth * a.dth * a.dth) * e_t -
            (3.0 * rr * a.dth * a.dth + 3.0 * r * a.dth * a.ddth) * e_r;
  return out;
}

Transition transition_onto(const OrbitSpec& orbit, double t0, double t1, const RefSample& from) {
  Transition tr;
  tr.t0_s = t0;
  tr.t1_s = t1;
  for (auto& c : tr.c) c.setZero();
  if (!(t1 > t0)) return tr;
  const RefSample o = sample(orbit, t0);
  const Eigen::Vector3d p0 = from.p_w - o.p_w, v0 = from.v_w - o.v_w, a0 = from.a_w - o.a_w;
  // Quintic from (p0, v0, a0) at tau = 0 to (0, 0, 0) at tau = T.
  const double T = t1 - t0, T2 = T * T, T3 = T2 * T;
  tr.c[0] = p0;
  tr.c[1] = v0;
  tr.c[2] = 0.5 * a0;
  tr.c[3] = (-20.0 * p0 - 12.0 * T * v0 - 3.0 * T2 * a0) / (2.0 * T3);
  tr.c[4] = (30.0 * p0 + 16.0 * T * v0 + 3.0 * T2 * a0) / (2.0 * T3 * T);
  tr.c[5] = (-12.0 * p0 - 6.0 * T * v0 - T2 * a0) / (2.0 * T3 * T2);
  return tr;
}

RefSample sample(const OrbitSpec& orbit, const Transition& tr, double t) {
  RefSample s = sample(orbit, t);
  if (!(tr.t1_s > tr.t0_s) || t >= tr.t1_s) return s;
  const double x = t < tr.t0_s ? 0.0 : t - tr.t0_s;
  const auto& c = tr.c;
  s.p_w += c[0] + x * (c[1] + x * (c[2] + x * (c[3] + x * (c[4] + x * c[5]))));
  s.v_w += c[1] + x * (2.0 * c[2] + x * (3.0 * c[3] + x * (4.0 * c[4] + x * 5.0 * c[5])));
  s.a_w += 2.0 * c[2] + x * (6.0 * c[3] + x * (12.0 * c[4] + x * 20.0 * c[5]));
  s.j_w += 6.0 * c[3] + x * (24.0 * c[4] + x * 60.0 * c[5]);
  return s;
}

std::size_t VehiclePlan::active_phase(double t) const {
  std::size_t k = 0;
  for (std::size_t i = 0; i < phases.size(); ++i)
    if (phases[i].t_start_s <= t) k = i;
  return k;
}

double VehiclePlan::last_tbg_end_s() const { return phases.empty() ? 0.0 : phases.back().t_tbg_end_s; }

}  // namespace kairos::plan
