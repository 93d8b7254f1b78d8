// Switching functions of the sliding-mode integrators sigma' = sw(S_q),
// eqs (13) and (46).
//
// Quaternion/frame convention of agent/control (see kairos/core/state.hpp):
// Hamilton, scalar first, q maps body -> world, omega in body frame, ENU/FLU.
#pragma once

#include <Eigen/Core>

namespace kairos::control {

/// Which switching function drives sigma' (eqs (13), (46)).
enum class Switching {
  /// sgn(x), as in the paper. sgn(0) = 0, so sigma(t0) = 0 stays 0 at t0.
  kSign,
  /// Boundary layer sat(x / phi): identical to sgn outside |x| > phi, linear
  /// inside. DEPARTURE from (13)/(46), selectable: it removes the 1 kHz
  /// chattering of sigma that sgn produces with sensor noise.
  kSaturation,
};

/// Component-wise switching function; phi > 0 is the boundary-layer width
/// (ignored for kSign).
inline Eigen::Vector3d switching(Switching kind, const Eigen::Vector3d& x, double phi) {
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i) {
    const double xi = x[i];
    if (kind == Switching::kSign) {
      r[i] = xi > 0.0 ? 1.0 : (xi < 0.0 ? -1.0 : 0.0);
    } else {
      const double s = xi / phi;
      r[i] = s > 1.0 ? 1.0 : (s < -1.0 ? -1.0 : s);
    }
  }
  return r;
}

}  // namespace kairos::control
