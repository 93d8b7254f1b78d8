// The installed kairos controller, 50 steps of 1 ms on a vehicle held at rest,
// level, 1 m below its reference: every command must be finite and the force
// u must point up, towards the reference (it starts at 0: the sliding
// surface is zero at t0 by construction). Exit 0 when so, 1 otherwise.
#include <cstdio>

#include "kairos/control/controller.hpp"
#include "kairos/core/state.hpp"

int main() {
  kairos::control::Controller c(kairos::control::catch_gains());
  kairos::core::VehicleState x;
  x.p_w = Eigen::Vector3d(0.0, 0.0, 1.0);
  kairos::control::Reference ref;
  ref.p_w = Eigen::Vector3d(0.0, 0.0, 2.0);
  kairos::core::Command cmd;
  for (int k = 0; k < 50; ++k) {
    cmd = c.update(k * 1e-3, 1e-3, x, ref);
    if (!kairos::core::is_finite(cmd)) {
      std::fprintf(stderr, "consumer: step %d: command not finite\n", k);
      return 1;
    }
  }
  const Eigen::Vector3d u = c.diagnostics().u;
  std::printf("thrust %.6g N, torque [%.3g %.3g %.3g] N m, u [%.3g %.3g %.3g] N\n", cmd.thrust_n, cmd.torque_b.x(),
              cmd.torque_b.y(), cmd.torque_b.z(), u.x(), u.y(), u.z());
  if (!(u.z() > 0.0)) {
    std::fprintf(stderr, "consumer: expected u_z > 0 after 50 ms 1 m below the reference\n");
    return 1;
  }
  return 0;
}
