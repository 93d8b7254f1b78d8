// The controller's per-update cost in wall-clock time (label bench: the
// figure depends on the machine and its load, so it is no unit test).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "kairos/control/controller.hpp"
#include "kairos/dynamics/airframe.hpp"

namespace {
using namespace kairos;
}  // namespace

TEST(ClosedLoopCost, OneControllerUpdateIsWellUnderAMicrosecond) {
  // Time 20 000 updates of a hovering vehicle with varying inputs, and the
  // plant step alongside (printed, not asserted).
  control::Controller ctl(control::catch_gains());
  dynamics::RigidBody body(dynamics::AirframeParams{}, {}, core::VehicleState{});
  control::Reference ref;
  ref.p_w = Eigen::Vector3d(0.01, 0, 0);
  ref.tbg_end_s = 5.0;
  const int n = 20000;
  core::VehicleState x;
  core::Command cmd;
  double sink = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) {
    x.p_w.x() = 1e-3 * std::sin(0.001 * k);
    cmd = ctl.update(k * 1e-3, 1e-3, x, ref);
    sink += cmd.thrust_n;
  }
  const auto t1 = std::chrono::steady_clock::now();
  for (int k = 0; k < n; ++k) body.step(cmd, k * 1e-3, 1e-3);
  const auto t2 = std::chrono::steady_clock::now();
  const double ns_ctl = std::chrono::duration<double, std::nano>(t1 - t0).count() / n;
  const double ns_plant = std::chrono::duration<double, std::nano>(t2 - t1).count() / n;
  std::printf("[ figures  ] cost: controller update %.0f ns, plant RK4 step %.0f ns (sink %g)\n", ns_ctl, ns_plant,
              sink > 0 ? 1.0 : 0.0);
#ifdef NDEBUG
  // 1 us per update leaves the 1 kHz loop 99.9 % of its period; the bound is
  // generous for shared CI machines.
  EXPECT_LT(ns_ctl, 1000.0);
#endif
}
