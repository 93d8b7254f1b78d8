// Unit tests of the seeded sensor noise (sim/dynamics/sensor_noise.hpp).
// Reproducibility per (seed, vehicle id) is what lockstep determinism rests on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "kairos/core/quaternion.hpp"
#include "kairos/core/state.hpp"
#include "kairos/dynamics/sensor_noise.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using kairos::core::VehicleState;
using kairos::dynamics::NoiseParams;
using kairos::dynamics::SensorNoise;

NoiseParams AllChannels() {
  NoiseParams p;
  p.position_m = 0.02;
  p.velocity_mps = 0.05;
  p.attitude_rad = 0.01;
  p.rate_radps = 0.03;
  return p;
}

VehicleState SomeTruth() {
  VehicleState s;
  s.p_w = Vector3d(1.0, -2.0, 3.0);
  s.v_w = Vector3d(0.1, 0.2, -0.3);
  s.q_wb = kairos::core::quat_from_rpy(0.3, -0.2, 1.4);
  s.omega_b = Vector3d(0.5, -0.4, 0.2);
  return s;
}

bool BitEqual(const VehicleState& a, const VehicleState& b) {
  return a.p_w == b.p_w && a.v_w == b.v_w && a.q_wb.coeffs() == b.q_wb.coeffs() && a.omega_b == b.omega_b;
}

TEST(SensorNoise, SameSeedAndVehicleIdGiveTheSameSequenceBitForBit) {
  SensorNoise a(AllChannels(), 12345, 7), b(AllChannels(), 12345, 7);
  const VehicleState truth = SomeTruth();
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(BitEqual(a.measure(truth), b.measure(truth))) << "step " << k;
}

TEST(SensorNoise, DifferentVehicleIdsOrSeedsGiveDifferentSequences) {
  const VehicleState truth = SomeTruth();
  SensorNoise base(AllChannels(), 12345, 0);
  SensorNoise other_id(AllChannels(), 12345, 1);
  SensorNoise other_seed(AllChannels(), 12346, 0);
  // Seeds differing only in the high 32-bit word must differ too.
  SensorNoise other_high_seed(AllChannels(), 12345 + (std::uint64_t{1} << 32), 0);
  int same_id = 0, same_seed = 0, same_high = 0;
  for (int k = 0; k < 100; ++k) {
    const VehicleState m = base.measure(truth);
    same_id += m.p_w == other_id.measure(truth).p_w;
    same_seed += m.p_w == other_seed.measure(truth).p_w;
    same_high += m.p_w == other_high_seed.measure(truth).p_w;
  }
  EXPECT_EQ(same_id, 0);
  EXPECT_EQ(same_seed, 0);
  EXPECT_EQ(same_high, 0);
}

TEST(SensorNoise, SequenceOfOneVehicleDoesNotDependOnOtherVehicles) {
  // Interleaving other generators must not change vehicle 3's stream.
  const VehicleState truth = SomeTruth();
  SensorNoise alone(AllChannels(), 99, 3);
  std::vector<VehicleState> expected;
  for (int k = 0; k < 50; ++k) expected.push_back(alone.measure(truth));
  std::vector<SensorNoise> fleet;
  for (std::uint32_t id = 0; id < 6; ++id) fleet.emplace_back(AllChannels(), 99, id);
  for (int k = 0; k < 50; ++k) {
    for (std::uint32_t id = 6; id-- > 0;) {  // reverse order on purpose
      const VehicleState m = fleet[id].measure(truth);
      if (id == 3) {
        ASSERT_TRUE(BitEqual(m, expected[static_cast<std::size_t>(k)])) << "step " << k;
      }
    }
  }
}

TEST(SensorNoise, SampleStandardDeviationsMatchTheConfiguredSigmas) {
  // N = 1e5 draws per axis. For Gaussian samples the standard error of the
  // sample std is sigma / sqrt(2N) = 0.22 % of sigma and that of the mean is
  // sigma / sqrt(N) = 0.32 %: +-5 % on the std is > 20 standard errors and
  // +-2 % on the mean is > 6, so a correct generator never fails (and the
  // seed is fixed anyway), while a wrong scale (e.g. variance used as std,
  // or sigma / 2) is off by far more than 5 %.
  const NoiseParams p = AllChannels();
  SensorNoise noise(p, 2024, 5);
  const VehicleState truth = SomeTruth();
  const int n = 100000;
  // Per channel, per axis: sums of e and e^2, e = measured - truth.
  double sum[4][3] = {}, sum2[4][3] = {};
  for (int k = 0; k < n; ++k) {
    const VehicleState m = noise.measure(truth);
    // Attitude error as a body-frame rotation vector: q_m = q (x) exp(dtheta).
    const Vector3d dtheta = kairos::core::quat_log(truth.q_wb.conjugate() * m.q_wb);
    const Vector3d e[4] = {m.p_w - truth.p_w, m.v_w - truth.v_w, dtheta, m.omega_b - truth.omega_b};
    for (int c = 0; c < 4; ++c)
      for (int i = 0; i < 3; ++i) {
        sum[c][i] += e[c][i];
        sum2[c][i] += e[c][i] * e[c][i];
      }
  }
  const double sigma[4] = {p.position_m, p.velocity_mps, p.attitude_rad, p.rate_radps};
  const char* names[4] = {"position", "velocity", "attitude", "rate"};
  for (int c = 0; c < 4; ++c)
    for (int i = 0; i < 3; ++i) {
      const double mean = sum[c][i] / n;
      const double sd = std::sqrt(sum2[c][i] / n - mean * mean);
      EXPECT_NEAR(sd / sigma[c], 1.0, 0.05) << names[c] << " axis " << i;
      EXPECT_NEAR(mean / sigma[c], 0.0, 0.02) << names[c] << " axis " << i;
    }
}

TEST(SensorNoise, AxesAndChannelsAreUncorrelated) {
  // Sample correlation of independent draws has standard error 1/sqrt(N) =
  // 0.0032 for N = 1e5; |r| < 0.02 is > 6 standard errors. A generator that
  // reused one draw for several axes would give |r| = 1.
  SensorNoise noise(AllChannels(), 77, 1);
  const VehicleState truth = SomeTruth();
  const int n = 100000;
  double sxy = 0, sxz = 0, spv = 0, sxx = 0, syy = 0, szz = 0, svv = 0;
  for (int k = 0; k < n; ++k) {
    const VehicleState m = noise.measure(truth);
    const Vector3d e = m.p_w - truth.p_w;
    const double ev = m.v_w.x() - truth.v_w.x();
    sxy += e.x() * e.y();
    sxz += e.x() * e.z();
    spv += e.x() * ev;
    sxx += e.x() * e.x();
    syy += e.y() * e.y();
    szz += e.z() * e.z();
    svv += ev * ev;
  }
  EXPECT_LT(std::fabs(sxy / std::sqrt(sxx * syy)), 0.02);
  EXPECT_LT(std::fabs(sxz / std::sqrt(sxx * szz)), 0.02);
  EXPECT_LT(std::fabs(spv / std::sqrt(sxx * svv)), 0.02);
}

TEST(SensorNoise, ZeroSigmasReturnTheTruthExactly) {
  SensorNoise noise(NoiseParams{}, 1, 2);
  EXPECT_FALSE(NoiseParams{}.enabled());
  const VehicleState truth = SomeTruth();
  for (int k = 0; k < 10; ++k) EXPECT_TRUE(BitEqual(noise.measure(truth), truth));
}

TEST(SensorNoise, ChannelsWithZeroSigmaStayExactWhileOthersAreNoisy) {
  const VehicleState truth = SomeTruth();
  {
    NoiseParams p;
    p.position_m = 0.1;  // only position
    SensorNoise noise(p, 5, 0);
    for (int k = 0; k < 100; ++k) {
      const VehicleState m = noise.measure(truth);
      EXPECT_NE(m.p_w, truth.p_w);
      EXPECT_EQ(m.v_w, truth.v_w);
      EXPECT_EQ(m.q_wb.coeffs(), truth.q_wb.coeffs()) << "attitude with zero sigma must be untouched";
      EXPECT_EQ(m.omega_b, truth.omega_b);
    }
  }
  {
    NoiseParams p;
    p.attitude_rad = 0.01;  // only attitude
    SensorNoise noise(p, 5, 0);
    const VehicleState m = noise.measure(truth);
    EXPECT_EQ(m.p_w, truth.p_w);
    EXPECT_EQ(m.v_w, truth.v_w);
    EXPECT_NE(m.q_wb.coeffs(), truth.q_wb.coeffs());
    EXPECT_EQ(m.omega_b, truth.omega_b);
  }
}

TEST(SensorNoise, DrawsTwelveNumbersPerMeasurementWhateverChannelsAreEnabled) {
  // The header promises 12 draws per measurement when enabled, so one
  // channel's realisation does not change when another channel is switched
  // on or off (comparable runs across noise configurations).
  const VehicleState truth = SomeTruth();
  NoiseParams only_position;
  only_position.position_m = 0.02;
  NoiseParams all = AllChannels();
  all.position_m = 0.02;
  SensorNoise a(only_position, 31, 4), b(all, 31, 4);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(a.measure(truth).p_w, b.measure(truth).p_w) << "step " << k;
}

TEST(SensorNoise, MeasuredQuaternionIsUnitAndCloseToTheTruth) {
  NoiseParams p;
  p.attitude_rad = 0.05;
  SensorNoise noise(p, 8, 8);
  VehicleState truth = SomeTruth();
  for (int k = 0; k < 10000; ++k) {
    truth.q_wb = kairos::core::quat_from_rpy(0.001 * k, -0.0005 * k, 0.002 * k);
    const VehicleState m = noise.measure(truth);
    // normalized() leaves |q| within ~2 ulp of 1.
    ASSERT_NEAR(m.q_wb.norm(), 1.0, 1e-15) << "step " << k;
    // 3 axes of 0.05 rad: |dtheta| > 0.5 rad would be a 10-sigma event.
    ASSERT_LT(kairos::core::attitude_angle(m.q_wb, truth.q_wb), 0.5) << "step " << k;
  }
}

TEST(SensorNoise, AttitudeNoiseIsABodyFrameRotation) {
  // With the same draws, q_m = q (x) exp(dtheta): the error q^-1 q_m is the
  // same whatever the true attitude, while a world-frame perturbation
  // exp(dtheta) (x) q would make it depend on q.
  NoiseParams p;
  p.attitude_rad = 0.02;
  SensorNoise n1(p, 3, 3), n2(p, 3, 3);
  VehicleState t1 = SomeTruth(), t2 = SomeTruth();
  t2.q_wb = kairos::core::quat_from_rpy(-1.0, 0.7, 2.5);
  for (int k = 0; k < 100; ++k) {
    const Quaterniond e1 = t1.q_wb.conjugate() * n1.measure(t1).q_wb;
    const Quaterniond e2 = t2.q_wb.conjugate() * n2.measure(t2).q_wb;
    // Products/normalisation of unit quaternions: a few ulp each -> 1e-14.
    ASSERT_LE((e1.coeffs() - e2.coeffs()).norm(), 1e-14) << "step " << k;
  }
}

}  // namespace
