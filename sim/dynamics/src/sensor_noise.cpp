#include "kairos/dynamics/sensor_noise.hpp"

#include <cmath>

#include "kairos/core/quaternion.hpp"

namespace kairos::dynamics {

namespace {

// Ziggurat tables for 128 layers: x[i] are the layer edges, r[i] = x[i+1]/x[i].
constexpr int kLayers = 128;
constexpr double kR = 3.442619855899;         // start of the tail
constexpr double kV = 9.91256303526217e-3;    // area of each layer
struct Tables {
  double x[kLayers + 1];
  double r[kLayers];
  Tables() {
    double f = std::exp(-0.5 * kR * kR);
    x[0] = kV / f;
    x[1] = kR;
    x[kLayers] = 0.0;
    for (int i = 2; i < kLayers; ++i) {
      x[i] = std::sqrt(-2.0 * std::log(kV / x[i - 1] + f));
      f = std::exp(-0.5 * x[i] * x[i]);
    }
    for (int i = 0; i < kLayers; ++i) r[i] = x[i + 1] / x[i];
  }
};
const Tables& tables() {
  static const Tables t;
  return t;
}

}  // namespace

NormalRng::NormalRng(std::uint64_t seed) : gen_(seed) {}

double NormalRng::uniform() { return (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53; }

double NormalRng::normal() {
  const Tables& T = tables();
  for (;;) {
    const std::uint64_t bits = next();
    const int i = static_cast<int>(bits & 0x7f);
    const double u = 2.0 * ((static_cast<double>(bits >> 11) + 0.5) * 0x1.0p-53) - 1.0;  // (-1, 1)
    if (std::fabs(u) < T.r[i]) return u * T.x[i];  // inside a rectangle: most draws end here
    if (i == 0) {                                   // the tail beyond kR
      double x, y;
      do {
        x = std::log(uniform()) / kR;
        y = std::log(uniform());
      } while (-2.0 * y < x * x);
      return u < 0 ? x - kR : kR - x;
    }
    const double x = u * T.x[i];  // in a wedge: accept under the density
    const double f0 = std::exp(-0.5 * (T.x[i] * T.x[i] - x * x));
    const double f1 = std::exp(-0.5 * (T.x[i + 1] * T.x[i + 1] - x * x));
    if (f1 + uniform() * (f0 - f1) < 1.0) return x;
  }
}

SensorNoise::SensorNoise(const NoiseParams& params, std::uint64_t seed, std::uint32_t vehicle_id)
    : params_(params), rng_(seed * 0x9e3779b97f4a7c15ULL ^ (static_cast<std::uint64_t>(vehicle_id) << 32 | 0x6b61u)) {}

// Always consume one number, whatever sigma: measure() then draws exactly 12
// per call as the header promises, so one channel's realisation does not
// change when another channel's sigma is switched on or off.
double SensorNoise::draw(double sigma) {
  const double n = rng_.normal();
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
