// The sim's target (issue #16): drift, gusts, scripted path, fixes; seeded
// and stepped by the world, so two worlds with one seed agree bit for bit.
#include <gtest/gtest.h>

#include <cmath>

#include "kairos/world/world.hpp"

using namespace kairos::world;

namespace {
TargetConfig drift(double gust) {
  TargetConfig c;
  c.enabled = true;
  c.start_w = Eigen::Vector3d(1, 1, 1);
  c.velocity_w_mps = Eigen::Vector3d(0.2, 0, 0);
  c.gust_psd_m2ps3 = gust;
  c.fix_stddev_m = 0.005;
  c.fix_every_steps = 20;
  c.seed = 3;
  return c;
}
}  // namespace

TEST(TargetMotion, ConstantDriftMovesAtItsVelocity) {
  Target t(drift(0.0), 1e-3);
  for (std::uint64_t k = 0; k < 5000; ++k) t.step(k);
  EXPECT_NEAR((t.position() - Eigen::Vector3d(2, 1, 1)).norm(), 0.0, 1e-9);
}

TEST(TargetMotion, GustsWanderTheVelocityBySqrtQt) {
  // Over many seeds the velocity change after T has variance q T per axis.
  const double q = 1e-2, T = 1.0;
  double sum_sq = 0.0;
  const int seeds = 200;
  for (int s = 0; s < seeds; ++s) {
    TargetConfig c = drift(q);
    c.seed = static_cast<std::uint64_t>(s) + 1;
    Target t(c, 1e-3);
    for (std::uint64_t k = 0; k < 1000; ++k) t.step(k);
    sum_sq += (t.velocity() - c.velocity_w_mps).squaredNorm() / 3.0;
  }
  // 600 samples of a chi-square: the variance estimate is within ~6 % (1 sigma).
  EXPECT_NEAR(sum_sq / seeds, q * T, 0.25 * q * T);
}

TEST(TargetMotion, ThePathIsFollowedPiecewiseLinearly) {
  TargetConfig c;
  c.enabled = true;
  c.path = {{1.0, {0, 0, 1}}, {3.0, {2, 0, 1}}};
  Target t(c, 0.5);
  EXPECT_EQ(t.position(), Eigen::Vector3d(0, 0, 1));  // held before the first waypoint
  for (std::uint64_t k = 0; k < 4; ++k) t.step(k);     // t = 2 s
  EXPECT_NEAR((t.position() - Eigen::Vector3d(1, 0, 1)).norm(), 0.0, 1e-12);
  for (std::uint64_t k = 4; k < 10; ++k) t.step(k);    // t = 5 s: held after the last
  EXPECT_EQ(t.position(), Eigen::Vector3d(2, 0, 1));
}

TEST(TargetMotion, FixesComeAtTheirRateWithTheirNoise) {
  Target t(drift(0.0), 1e-3);
  double sum_sq = 0.0;
  int n = 0;
  for (std::uint64_t k = 0; k < 20000; ++k) {
    const auto z = t.fix(k);
    EXPECT_EQ(z.has_value(), k % 20 == 0);
    if (z) {
      sum_sq += (*z - t.position()).squaredNorm() / 3.0;
      ++n;
    }
    t.step(k);
  }
  EXPECT_EQ(n, 1000);
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.005, 0.0005);  // 3000 draws: ~1.3 % (1 sigma)
}

TEST(TargetMotion, TheWorldStepsItTheSameForTheSameSeed) {
  WorldConfig wc;
  wc.target = drift(1e-3);
  World a(wc), b(wc);
  std::vector<kairos::core::Command> none;
  for (int k = 0; k < 500; ++k) {
    const auto za = a.measure_target(), zb = b.measure_target();
    ASSERT_EQ(za.has_value(), zb.has_value());
    if (za) {
      EXPECT_EQ(*za, *zb);
    }
    a.step(none);
    b.step(none);
  }
  EXPECT_EQ(a.target().position(), b.target().position());
  wc.target.seed = 4;
  World c(wc);
  for (int k = 0; k < 500; ++k) c.step(none);
  EXPECT_NE(a.target().position(), c.target().position());
}
