// The agent's delay predictor (agent/node/src/delay_predictor.hpp) against
// the plant it never sees: the project's RigidBody (RK4, non-diagonal
// inertia, a constant disturbance force and torque) driven by excited
// commands, each applied D steps after the state it answers, exactly as the
// sim's playout does.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "delay_predictor.hpp"
#include "kairos/dynamics/airframe.hpp"

namespace {

using kairos::agent_node::DelayPredictor;
using kairos::core::Command;
using kairos::core::VehicleState;

constexpr double kDt = 1e-3;

struct Flight {
  double pos_err_m = 0, rate_err = 0, att_err_rad = 0;          // predictor, at the end
  double pos_err_kin = 0, rate_err_kin = 0, att_err_kin = 0;    // constant v, omega
  Eigen::Vector3d rate_gain = Eigen::Vector3d::Zero();
  double thrust_gain = 0;
};

double angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b); }

// Flies `steps` steps with delay D; the commands are hover thrust plus
// random torques and thrust steps held 20 ms (the excitation of a busy
// controller) on a slow rate damper; compares the prediction of step k + D with the truth there.
Flight fly(std::uint64_t d, std::uint64_t steps) {
  kairos::dynamics::AirframeParams af;  // defaults: 0.5 kg, non-diagonal J
  kairos::dynamics::DisturbanceParams dist;
  dist.start_s = 0;
  dist.force_w_n = Eigen::Vector3d(0.3, -0.2, 0.1);
  dist.torque_b_nm = Eigen::Vector3d(5e-3, -3e-3, 2e-3);
  VehicleState x0;
  x0.p_w = Eigen::Vector3d(0, 0, 1);
  kairos::dynamics::RigidBody body(af, dist, x0);
  DelayPredictor pred(d, kDt);
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<Command> answer(steps + 1);  // the command answering state k
  std::vector<VehicleState> truth(steps + 1), predicted(steps + 1);
  Command hold;
  for (std::uint64_t k = 0; k <= steps; ++k) {
    truth[k] = body.state();
    predicted[k] = pred.predict(k, truth[k]);
    if (k % 20 == 0) {
      hold.thrust_n = af.mass_kg * 9.81 * (1.0 + 0.2 * n01(rng));
      hold.torque_b = 0.02 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    }
    // A slow rate damper keeps the airframe from tumbling (as a controller
    // would: the gyroscopic term stays small), stable over the delay.
    Command c = hold;
    c.torque_b -= 0.02 * truth[k].omega_b;
    answer[k] = c;
    pred.sent(k, c);
    const Command applied = k >= d ? answer[k - d] : Command{};
    if (k < steps) body.step(applied, static_cast<double>(k) * kDt, kDt);
  }
  Flight f;
  const std::uint64_t k = steps - d;  // the prediction made at k is for k + d
  const VehicleState& tr = truth[k + d];
  const VehicleState& m = truth[k];
  f.pos_err_m = (predicted[k].p_w - tr.p_w).norm();
  f.rate_err = (predicted[k].omega_b - tr.omega_b).norm();
  f.att_err_rad = angle(predicted[k].q_wb, tr.q_wb);
  const double T = static_cast<double>(d) * kDt;
  f.pos_err_kin = (m.p_w + m.v_w * T - tr.p_w).norm();
  f.rate_err_kin = (m.omega_b - tr.omega_b).norm();
  f.att_err_kin = angle(m.q_wb, tr.q_wb);
  f.rate_gain = pred.rate_gain();
  f.thrust_gain = pred.thrust_gain();
  return f;
}

// The identified gains are the plant's: 1/J_jj within 10 % (the products of
// inertia are 2-3 % of the diagonal, the gyroscopic term small at these
// rates) and 1/m within 2 %.
TEST(DelayPredictor, IdentifiesTheInputGainsOfAnUnknownPlant) {
  const Flight f = fly(40, 3000);
  kairos::dynamics::AirframeParams af;
  for (int a = 0; a < 3; ++a)
    EXPECT_NEAR(f.rate_gain[a], 1.0 / af.inertia_kgm2(a, a), 0.1 / af.inertia_kgm2(a, a)) << "axis " << a;
  EXPECT_NEAR(f.thrust_gain, 1.0 / af.mass_kg, 0.02 / af.mass_kg);
}

// Over a 40-step delay with the commands in flight, the prediction is closer
// to the true state than holding velocity and rates: attitude and position
// at least 10x, body rates at least 5x (what remains there is the products of
// inertia and the gyroscopic term, outside the per-axis model; measured 7x).
TEST(DelayPredictor, PredictsBetterThanConstantRates) {
  const Flight f = fly(40, 3000);
  std::printf("errors at k + D, predictor vs constant rates: omega %.3g vs %.3g rad/s, attitude %.3g vs %.3g rad, "
              "position %.3g vs %.3g m\n",
              f.rate_err, f.rate_err_kin, f.att_err_rad, f.att_err_kin, f.pos_err_m, f.pos_err_kin);
  EXPECT_LT(f.rate_err, 0.2 * f.rate_err_kin) << f.rate_err << " vs " << f.rate_err_kin;
  EXPECT_LT(f.att_err_rad, 0.1 * f.att_err_kin) << f.att_err_rad << " vs " << f.att_err_kin;
  EXPECT_LT(f.pos_err_m, 0.1 * f.pos_err_kin) << f.pos_err_m << " vs " << f.pos_err_kin;
}

// Before any data (step 0) it is the kinematic prediction: constant v, omega.
TEST(DelayPredictor, StartsKinematic) {
  DelayPredictor p(10, kDt);
  VehicleState x;
  x.v_w = Eigen::Vector3d(1, 0, 0);
  x.omega_b = Eigen::Vector3d(0, 0, 0.5);
  const VehicleState y = p.predict(0, x);
  EXPECT_NEAR(y.p_w.x(), 0.01, 1e-12);
  EXPECT_NEAR(y.omega_b.z(), 0.5, 1e-12);
  EXPECT_NEAR(y.q_wb.angularDistance(x.q_wb), 0.005, 1e-9);
}

}  // namespace
