// Time base generator, paper eqs (62)-(64).
#include <gtest/gtest.h>

#include <cmath>

#include "kairos/control/tbg.hpp"

using kairos::control::Tbg;

namespace {

// RK4 integration of z' = -rho(t) z, (62), at step h from t0 to t_b.
double integrate_ratio(const Tbg& tbg, double h) {
  const double rho0 = 1.0 + tbg.epsilon();
  double z = 1.0;
  const int n = static_cast<int>(std::lround((tbg.tb() - tbg.t0()) / h));
  for (int i = 0; i < n; ++i) {
    const double t = tbg.t0() + i * h;
    auto f = [&](double tt, double zz) { return -tbg.rho(tt, rho0) * zz; };
    const double k1 = f(t, z);
    const double k2 = f(t + 0.5 * h, z + 0.5 * h * k1);
    const double k3 = f(t + 0.5 * h, z + 0.5 * h * k2);
    // At t_b itself the window is closed (rho = 0); evaluate just inside it.
    const double k4 = f(std::min(t + h, tbg.tb() - 1e-12), z + h * k3);
    z += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return z;
}

}  // namespace

TEST(Tbg, ChiGoesFromZeroToOneWithFlatEnds) {
  const Tbg tbg(2.0, 7.0, 1e-3, 0.1);
  EXPECT_DOUBLE_EQ(tbg.chi(2.0), 0.0);
  EXPECT_DOUBLE_EQ(tbg.chi(7.0), 1.0);
  EXPECT_DOUBLE_EQ(tbg.chi_dot(2.0), 0.0);
  // Just inside t_b: chi' = 30 s^2 (1-s)^2 / T is O((1-s)^2), i.e. ~ 0.
  EXPECT_NEAR(tbg.chi_dot(7.0 - 1e-9), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(tbg.chi_dot(7.0), 0.0);
  // Half way: chi = 1/2, chi' = 30/16 / T (the bell's peak).
  EXPECT_NEAR(tbg.chi(4.5), 0.5, 1e-15);
  EXPECT_NEAR(tbg.chi_dot(4.5), 30.0 / 16.0 / 5.0, 1e-15);
  // chi' is the derivative of chi (central difference, O(h^2) ~ 1e-10).
  for (double t = 2.1; t < 7.0; t += 0.37) {
    const double h = 1e-5;
    EXPECT_NEAR(tbg.chi_dot(t), (tbg.chi(t + h) - tbg.chi(t - h)) / (2 * h), 1e-8) << t;
  }
  // Monotone.
  double prev = -1.0;
  for (double t = 1.0; t < 8.0; t += 0.01) {
    EXPECT_GE(tbg.chi(t), prev);
    prev = tbg.chi(t);
  }
}

TEST(Tbg, RhoVanishesAtBothEndsAndOutsideTheWindow) {
  const Tbg tbg(0.0, 5.0, 1e-3, 0.1);
  EXPECT_DOUBLE_EQ(tbg.rho(0.0, 1.1), 0.0);
  EXPECT_DOUBLE_EQ(tbg.rho(5.0, 1.1), 0.0);  // rho(t_b) = 0, not > 0 as the paper says
  EXPECT_DOUBLE_EQ(tbg.rho(-1.0, 1.1), 0.0);
  EXPECT_DOUBLE_EQ(tbg.rho(6.0, 1.1), 0.0);
  EXPECT_GT(tbg.rho(2.5, 1.1), 0.0);
  EXPECT_TRUE(tbg.active(0.0));
  EXPECT_FALSE(tbg.active(5.0));
  const Tbg empty(3.0, 3.0, 1e-3, 0.1);
  EXPECT_FALSE(empty.active(3.0));
  EXPECT_DOUBLE_EQ(empty.rho(3.0, 1.1), 0.0);
}

TEST(Tbg, IntegratingEq62GivesTheCorrectedClosedFormAtTb) {
  // 1 ms RK4, the controller's rate. Tolerance 1 % (brief); RK4 at 1 ms on a
  // smooth rho is far better than that, the bound is met with a wide margin.
  for (double delta : {1e-3, 1e-2, 0.05}) {
    for (double eps : {0.05, 0.1, 0.3}) {
      const Tbg tbg(1.0, 6.0, delta, eps);
      const double z = integrate_ratio(tbg, 1e-3);
      const double expected = std::pow(delta / (1.0 + delta), 1.0 + eps);
      EXPECT_NEAR(z / expected, 1.0, 0.01) << "delta " << delta << " eps " << eps;
      EXPECT_NEAR(tbg.solution_ratio(6.0) / expected, 1.0, 1e-12);
    }
  }
}

TEST(Tbg, LiteralEq64MissesTheNormalisationByOnePlusDelta) {
  // With delta = 0.05 the paper's z(t_b) = z(t0) delta^(1+eps) is off by
  // (1 + delta)^(1+eps) = 5.5 %, far beyond the integration error.
  const double delta = 0.05, eps = 0.1;
  const Tbg tbg(0.0, 5.0, delta, eps);
  const double z = integrate_ratio(tbg, 1e-3);
  const double literal = std::pow(delta, 1.0 + eps);
  EXPECT_GT(std::fabs(z / literal - 1.0), 0.04);
}

TEST(Tbg, ClosedFormMatchesTheIntegrationThroughoutTheWindow) {
  const Tbg tbg(0.0, 2.0, 1e-3, 0.1);
  const double rho0 = 1.1, h = 1e-3;
  double z = 1.0;
  for (int i = 0; i < 2000; ++i) {
    const double t = i * h;
    // midpoint rule, O(h^2)
    const double tm = t + 0.5 * h;
    z *= std::exp(-tbg.rho(tm, rho0) * h);
    const double ref = tbg.solution_ratio(t + h);
    ASSERT_NEAR(z / ref, 1.0, 0.01) << t;
  }
}
