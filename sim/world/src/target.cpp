#include "kairos/world/target.hpp"

#include <cmath>
#include <stdexcept>

namespace kairos::world {

Target::Target(const TargetConfig& c, double dt_s)
    : config_(c),
      dt_(dt_s),
      p_(c.path.empty() ? c.start_w : Eigen::Vector3d::Zero()),
      v_(c.path.empty() ? c.velocity_w_mps : Eigen::Vector3d::Zero()),
      // Streams of their own: the vehicles' sensor noise does not shift when a
      // target is added, and the gusts do not shift with the fix rate.
      gust_rng_(c.seed * 0x9e3779b97f4a7c15ULL ^ 0x7461726765740001ULL),
      fix_rng_(c.seed * 0x9e3779b97f4a7c15ULL ^ 0x7461726765740002ULL) {
  if (c.fix_every_steps == 0) throw std::invalid_argument("target: fix_every_steps must be >= 1");
  if (!(c.gust_psd_m2ps3 >= 0.0)) throw std::invalid_argument("target: gust_psd must be >= 0");
  for (std::size_t i = 1; i < c.path.size(); ++i)
    if (!(c.path[i].t_s > c.path[i - 1].t_s)) throw std::invalid_argument("target: path times must increase");
  if (!c.path.empty()) p_ = path_at(0.0);
}

Eigen::Vector3d Target::path_at(double t) const {
  const auto& w = config_.path;
  if (t <= w.front().t_s) return w.front().p_w;
  for (std::size_t i = 1; i < w.size(); ++i)
    if (t < w[i].t_s) {
      const double s = (t - w[i - 1].t_s) / (w[i].t_s - w[i - 1].t_s);
      return w[i - 1].p_w + s * (w[i].p_w - w[i - 1].p_w);
    }
  return w.back().p_w;
}

void Target::step(std::uint64_t k) {
  if (!config_.enabled) return;
  if (!config_.path.empty()) {
    const double t1 = static_cast<double>(k + 1) * dt_;
    const Eigen::Vector3d p1 = path_at(t1);
    v_ = (p1 - p_) / dt_;
    p_ = p1;
    return;
  }
  // Exact for the constant velocity over the step; the gust is an impulse at
  // the step's end (Euler-Maruyama of dv = sqrt(q) dW).
  p_ += v_ * dt_;
  if (config_.gust_psd_m2ps3 > 0.0) {
    const double s = std::sqrt(config_.gust_psd_m2ps3 * dt_);
    for (int a = 0; a < 3; ++a) v_[a] += s * gust_rng_.normal();
  }
}

std::optional<Eigen::Vector3d> Target::fix(std::uint64_t k) {
  if (!config_.enabled || k % config_.fix_every_steps != 0) return std::nullopt;
  Eigen::Vector3d z = p_;
  if (config_.fix_stddev_m > 0.0)
    for (int a = 0; a < 3; ++a) z[a] += config_.fix_stddev_m * fix_rng_.normal();
  return z;
}

}  // namespace kairos::world
