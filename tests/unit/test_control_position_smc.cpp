// Position SMC (41)-(51) in ENU, with per-phase S_d and TBG.
#include <gtest/gtest.h>

#include "kairos/control/controller.hpp"
#include "kairos/control/position_smc.hpp"

using kairos::control::PositionSmc;
using kairos::control::Reference;

TEST(PositionSmc, StartsWithZeroForceOnTheSlidingSurface) {
  PositionSmc smc(kairos::control::catch_gains().position);
  Reference ref;
  ref.p_w = Eigen::Vector3d(1, 1, 1);
  ref.tbg_end_s = 5.0;
  const Eigen::Vector3d u = smc.update(0.0, 1e-3, Eigen::Vector3d(-1, 2, 0), Eigen::Vector3d(0.3, 0, -0.2), ref);
  EXPECT_EQ(smc.state().s_q.norm(), 0.0);  // S_q(t0) = 0: no reaching phase
  EXPECT_EQ(u.norm(), 0.0);                // sigma(t0) = 0 -> u(t0) = 0 (model-free take-off)
  EXPECT_TRUE(smc.state().in_tbg);
}

TEST(PositionSmc, PushesUpWhenBelowTheTargetInEnu) {
  // ENU sign of (51): u = -K_d S_r. Falling below the target (xi_e_z < 0,
  // xi_e_z' < 0) must raise u_z.
  PositionSmc smc(kairos::control::catch_gains().position);
  Reference ref;  // no TBG window: constant alpha
  smc.update(0.0, 1e-3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ref);
  for (int k = 1; k < 100; ++k) {
    const double t = k * 1e-3;
    smc.update(t, 1e-3, Eigen::Vector3d(0, 0, -0.5 * 9.81 * t * t), Eigen::Vector3d(0, 0, -9.81 * t), ref);
  }
  EXPECT_GT(smc.state().u.z(), 1.0);
  EXPECT_NEAR(smc.state().u.x(), 0.0, 1e-12);
}

TEST(PositionSmc, NewPhaseRestartsSdSoThatAReferenceJumpDoesNotJumpU) {
  PositionSmc smc(kairos::control::catch_gains().position);
  Reference ref;
  ref.p_w = Eigen::Vector3d(1, 1, 1);
  ref.tbg_end_s = 5.0;
  Eigen::Vector3d p(1, 1, 1), v = Eigen::Vector3d::Zero();
  for (int k = 0; k < 5000; ++k) smc.update(k * 1e-3, 1e-3, p, v, ref);
  const Eigen::Vector3d sigma_before = smc.state().sigma;
  const Eigen::Vector3d u_before = smc.state().u;
  // Phase 1: the circle starts 0.5 m away and moving at 0.5 m/s.
  Reference ref1;
  ref1.p_w = Eigen::Vector3d(0.5, 1, 1);
  ref1.v_w = Eigen::Vector3d(0, -0.5, 0);
  ref1.phase = 1;
  ref1.phase_start_s = 5.0;
  ref1.tbg_end_s = 8.0;
  const Eigen::Vector3d u_after = smc.update(5.0, 1e-3, p, v, ref1);
  EXPECT_EQ(smc.state().s_q.norm(), 0.0);
  EXPECT_EQ(smc.state().sigma, sigma_before);          // gravity compensation kept
  EXPECT_LT((u_after - u_before).norm(), 1e-9);        // no jump in u
  EXPECT_GT(smc.state().s_d.norm(), 0.4);              // S_d carries the jump
  // S_d decays as e^{-k (t - t0)} and latches to 0 below 0_p (3.05e-4 m/s):
  // ln(0.5 / 3.05e-4) / 10 = 0.74 s.
  double t_latch = -1;
  for (int k = 1; k < 2000 && t_latch < 0; ++k) {
    smc.update(5.0 + k * 1e-3, 1e-3, p, v, ref1);
    if (smc.state().s_d_zero) t_latch = k * 1e-3;
  }
  EXPECT_NEAR(t_latch, std::log(0.5 / smc.params().zero_p) / smc.params().k, 2e-3);
}

// Safety envelope: |u| never exceeds u_max_n (direction kept), it is
// reported, and sigma stops integrating outward while saturated.
TEST(PositionSmcEnvelope, CapsTheForceAndStopsSigmaWindingWhileSaturated) {
  kairos::control::PositionSmcParams p;
  p.u_max_n = 5.0;
  PositionSmc smc(p);
  Reference ref;
  ref.p_w = Eigen::Vector3d(30.0, -20.0, 10.0);  // 38 m away, no TBG
  Eigen::Vector3d sigma_first;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d u = smc.update(k * 1e-3, 1e-3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ref);
    EXPECT_LE(u.norm(), p.u_max_n * (1 + 1e-12));
    if (k == 200) sigma_first = smc.state().sigma;
  }
  EXPECT_TRUE(smc.state().saturated);
  EXPECT_GT(smc.state().u.normalized().dot(ref.p_w.normalized()), 0.99);  // pushes toward the reference
  EXPECT_LT((smc.state().sigma - sigma_first).cwiseAbs().maxCoeff(), 1e-9);
}
