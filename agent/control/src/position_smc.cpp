#include "kairos/control/position_smc.hpp"

#include <cmath>

namespace kairos::control {

PositionSmc::PositionSmc(const PositionSmcParams& params) : params_(params) {}

void PositionSmc::reset() {
  st_ = PositionSmcState{};
  started_ = false;
  decay_dt_ = -1.0;
}

Eigen::Vector3d PositionSmc::update(double t, double dt, const Eigen::Vector3d& p_w, const Eigen::Vector3d& v_w,
                                    const Reference& ref) {
  const PositionSmcParams& p = params_;
  // A new phase (or the first step) starts a new TBG window and a new S_d.
  // DEPARTURE from (49): the paper's t2 is undefined; S_d restarts at each
  // phase start so that S_q(t0) = 0 for that phase. sigma is KEPT across
  // phases: it carries the (model-free) gravity compensation.
  const bool new_phase = !started_ || ref.phase != st_.phase;
  if (new_phase) {
    tbg_.configure(ref.phase_start_s, ref.tbg_end_s, p.tbg_delta, p.tbg_epsilon);
    st_.phase = ref.phase;
  }

  st_.e = p_w - ref.p_w;
  st_.e_dot = v_w - ref.v_w;
  st_.in_tbg = tbg_.active(t);
  if (st_.in_tbg) {
    st_.rho = tbg_.rho(t, 1.0 + p.tbg_epsilon);  // (63), rho0 = 1 + eps
    st_.s = st_.e_dot + st_.rho * st_.e;         // (48), alpha_bar -> rho(t) I
  } else {
    st_.rho = 0.0;
    st_.s = st_.e_dot + p.alpha.cwiseProduct(st_.e);  // (48)
  }

  if (new_phase) {
    st_.s_d = st_.s;  // (49) with t0 = phase start: S_q(t0) = 0
    st_.s_d_zero = false;
  } else if (!st_.s_d_zero) {
    if (dt != decay_dt_) {
      decay_dt_ = dt;
      decay_ = std::exp(-p.k * dt);
    }
    st_.s_d *= decay_;  // exact e^{-k (t - t0)} on a fixed step
    if (st_.s_d.norm() < p.zero_p) {  // practical zero (20)-(22)
      st_.s_d.setZero();
      st_.s_d_zero = true;
    }
  }
  started_ = true;

  st_.s_q = st_.s - st_.s_d;                           // (47)
  st_.sw = switching(p.switching, st_.s_q, p.phi);     // (46)
  st_.sigma += st_.sw * dt;
  Eigen::Vector3d s_r = st_.s_q + p.gamma.cwiseProduct(st_.sigma);  // (50)
  st_.u = -p.kd.cwiseProduct(s_r);  // (51) in ENU: u = -K_d S_r
  // Safety envelope (see u_max_n): undo this step's integration on the axes
  // where it pushed S_r outward, then cap |u| keeping its direction.
  const double un = st_.u.norm();
  st_.saturated = un > p.u_max_n;
  if (st_.saturated) {
    for (int i = 0; i < 3; ++i) {
      if (st_.sw[i] * s_r[i] > 0.0) st_.sigma[i] -= st_.sw[i] * dt;
    }
    s_r = st_.s_q + p.gamma.cwiseProduct(st_.sigma);
    st_.u = -p.kd.cwiseProduct(s_r);
    const double n2 = st_.u.norm();
    if (n2 > p.u_max_n) st_.u *= p.u_max_n / n2;
  }
  return st_.u;
}

}  // namespace kairos::control
