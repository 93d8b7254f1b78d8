#include "delay_predictor.hpp"

#include <algorithm>
#include <cmath>

namespace kairos::agent_node {

namespace {
// Forgetting: a memory of about 2 s of steps, so that c follows the wind
// while b stays well averaged over the sensor noise.
constexpr double kMemoryS = 2.0;
// Initial covariances, in the units of the parameters they belong to:
// rate gains b_j are 1/J (~100-300 rad/s^2 per N m for a 0.5 kg frame), the
// thrust gain 1/m (~2 m/s^2 per N), the offsets up to ~g.
constexpr double kP0RateGain = 1e6, kP0RateOffset = 1e2;
constexpr double kP0ThrustGain = 1e2, kP0ThrustOffset = 1e3;
// A gain is used only once its variance fell below this share of the prior
// (identified); before that the prediction is kinematic (b = 0).
constexpr double kIdentified = 1e-3;
// Physical bounds of an identified gain: never negative (J and m are
// positive), never beyond a frame 100x lighter than any in the envelope.
constexpr double kMaxRateGain = 1e5, kMaxThrustGain = 1e3;

template <int N>
void rls_update(Eigen::Matrix<double, N, 1>& theta, Eigen::Matrix<double, N, N>& P, const Eigen::Matrix<double, N, 1>& phi,
                double y, double lambda, const Eigen::Matrix<double, N, 1>& p0) {
  const Eigen::Matrix<double, N, 1> Pphi = P * phi;
  const double den = lambda + phi.dot(Pphi);
  if (!(den > 0) || !std::isfinite(y)) return;
  const Eigen::Matrix<double, N, 1> K = Pphi / den;
  theta += K * (y - phi.dot(theta));
  P = (P - K * Pphi.transpose()) / lambda;
  P = 0.5 * (P + P.transpose());
  // Without excitation forgetting would grow P without bound: cap it at the prior.
  for (int i = 0; i < N; ++i)
    if (P(i, i) > p0[i]) {
      const double s = std::sqrt(p0[i] / P(i, i));
      P.row(i) *= s;
      P.col(i) *= s;
    }
}

Eigen::Quaterniond rotate_body(const Eigen::Quaterniond& q, const Eigen::Vector3d& w, double dt) {
  const double a = w.norm() * dt;
  if (a < 1e-12) return q;
  const Eigen::Quaterniond dq(Eigen::AngleAxisd(a, w / w.norm()));
  return (q * dq).normalized();
}

double used_gain(double b, double var, double p0, double max) {
  return var < kIdentified * p0 ? std::clamp(b, 0.0, max) : 0.0;
}
}  // namespace

DelayPredictor::DelayPredictor(std::uint64_t delay_steps, double dt_s)
    : d_(delay_steps), dt_(dt_s), lambda_(1.0 - dt_s / kMemoryS) {
  for (auto& r : rot_) r.P = Eigen::Vector2d(kP0RateGain, kP0RateOffset).asDiagonal();
  th_.P = Eigen::Vector4d(kP0ThrustGain, kP0ThrustOffset, kP0ThrustOffset, kP0ThrustOffset).asDiagonal();
}

core::Command DelayPredictor::applied(std::uint64_t j) const {
  if (j < d_) return core::Command{};
  const std::uint64_t s = j - d_;
  // The newest sent command answering a state <= s.
  for (auto it = sent_.rbegin(); it != sent_.rend(); ++it)
    if (it->first <= s) return it->second;
  return core::Command{};
}

void DelayPredictor::sent(std::uint64_t k, const core::Command& c) {
  while (!sent_.empty() && sent_.back().first >= k) sent_.pop_back();  // a repeat of its step replaces it
  sent_.emplace_back(k, c);
  // Keep what applied() can still be asked for: steps >= prev_k_ (identification) - D.
  const std::uint64_t oldest = prev_k_ > 2 * d_ + 2 ? prev_k_ - 2 * d_ - 2 : 0;
  while (sent_.size() > 2 && sent_[1].first <= oldest) sent_.pop_front();
}

void DelayPredictor::identify(std::uint64_t k, const core::VehicleState& x) {
  if (!has_prev_ || k <= prev_k_) return;
  const std::uint64_t n = k - prev_k_;
  const double T = static_cast<double>(n) * dt_;
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  double thrust = 0;
  for (std::uint64_t j = prev_k_; j < k; ++j) {
    const core::Command c = applied(j);
    tau += c.torque_b;
    thrust += c.thrust_n;
  }
  tau /= static_cast<double>(n);
  thrust /= static_cast<double>(n);
  const Eigen::Vector3d wdot = (x.omega_b - prev_.omega_b) / T;
  for (int a = 0; a < 3; ++a)
    rls_update<2>(rot_[a].theta, rot_[a].P, Eigen::Vector2d(tau[a], 1.0), wdot[a], lambda_,
                  Eigen::Vector2d(kP0RateGain, kP0RateOffset));
  const Eigen::Vector3d z_b = prev_.q_wb.slerp(0.5, x.q_wb) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d acc = (x.v_w - prev_.v_w) / T;
  const double lam_axis = std::pow(lambda_, 1.0 / 3.0);  // three scalar updates per step
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector4d phi = Eigen::Vector4d::Zero();
    phi[0] = thrust * z_b[a];
    phi[1 + a] = 1.0;
    rls_update<4>(th_.theta, th_.P, phi, acc[a], lam_axis,
                  Eigen::Vector4d(kP0ThrustGain, kP0ThrustOffset, kP0ThrustOffset, kP0ThrustOffset));
  }
}

Eigen::Vector3d DelayPredictor::rate_gain() const {
  Eigen::Vector3d b;
  for (int a = 0; a < 3; ++a) b[a] = used_gain(rot_[a].theta[0], rot_[a].P(0, 0), kP0RateGain, kMaxRateGain);
  return b;
}

core::VehicleState DelayPredictor::predict(std::uint64_t k, const core::VehicleState& measured) {
  identify(k, measured);
  has_prev_ = true;
  prev_k_ = k;
  prev_ = measured;

  const Eigen::Vector3d b = rate_gain();
  Eigen::Vector3d c_w;
  for (int a = 0; a < 3; ++a) c_w[a] = b[a] > 0 ? rot_[a].theta[1] : 0.0;
  const double b_t = used_gain(th_.theta[0], th_.P(0, 0), kP0ThrustGain, kMaxThrustGain);
  const Eigen::Vector3d c_v = b_t > 0 ? Eigen::Vector3d(th_.theta.tail<3>()) : Eigen::Vector3d::Zero();

  core::VehicleState x = measured;
  for (std::uint64_t j = k; j < k + d_; ++j) {
    const core::Command c = applied(j);
    const Eigen::Vector3d w0 = x.omega_b;
    x.omega_b += dt_ * (b.cwiseProduct(c.torque_b) + c_w);
    x.q_wb = rotate_body(x.q_wb, 0.5 * (w0 + x.omega_b), dt_);
    const Eigen::Vector3d v0 = x.v_w;
    x.v_w += dt_ * (b_t * c.thrust_n * (x.q_wb * Eigen::Vector3d::UnitZ()) + c_v);
    x.p_w += dt_ * 0.5 * (v0 + x.v_w);
  }
  return x;
}

}  // namespace kairos::agent_node
