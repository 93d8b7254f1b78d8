#include "kairos/dynamics/sensor_noise.hpp"

#include "kairos/core/quaternion.hpp"

namespace kairos::dynamics {

SensorNoise::SensorNoise(const NoiseParams& params, std::uint64_t seed, std::uint32_t vehicle_id)
    : params_(params) {
  // Distinct, reproducible stream per (seed, vehicle): seed_seq mixes both words.
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), vehicle_id, 0x6b61u};
  rng_.seed(seq);
}

// Always consume one number, whatever sigma: measure() then draws exactly 12
// per call as the header promises, so one channel's realisation does not
// change when another channel's sigma is switched on or off.
double SensorNoise::draw(double sigma) {
  const double n = normal_(rng_);
  return sigma > 0.0 ? sigma * n : 0.0;
}

core::VehicleState SensorNoise::measure(const core::VehicleState& truth) {
  if (!params_.enabled()) return truth;
  core::VehicleState m = truth;
  for (int i = 0; i < 3; ++i) m.p_w[i] += draw(params_.position_m);
  for (int i = 0; i < 3; ++i) m.v_w[i] += draw(params_.velocity_mps);
  Eigen::Vector3d dtheta;
  for (int i = 0; i < 3; ++i) dtheta[i] = draw(params_.attitude_rad);
  m.q_wb = (truth.q_wb * core::quat_exp(dtheta)).normalized();  // small body-frame rotation
  for (int i = 0; i < 3; ++i) m.omega_b[i] += draw(params_.rate_radps);
  return m;
}

}  // namespace kairos::dynamics
