#include "kairos/record/recorder.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "kairos/core/quaternion.hpp"

namespace kairos::record {

namespace {
constexpr double kRadToDeg = 57.295779513082320876798154814105;
// full_flips: a flip is one rotation of the thrust axis b3 through inverted
// flight. b3 must leave the upright cone (b3 . e_z >= cos 60 deg), reach the
// inverted cone (b3 . e_z <= -cos 60 deg), and re-enter the upright cone from
// the side opposite to the one it left by (the horizontal parts of b3 at the
// first step out and the last step before re-entry point into opposite half
// planes). The flip counts when b3 is upright again. The 120 deg gap between
// the cones is the hysteresis: sensor-level wobble, hover, a circle (b3 coning
// a few degrees about e_z, however long) or a steep bank below 120 deg never
// counts; nor does pitching over past inverted and back the same way. An
// excursion already under way at step 0, or still under way at the end, is
// not a flip.
constexpr double kUprightCos = 0.5;     // cos 60 deg
constexpr double kInvertedCos = -0.5;   // cos 120 deg
constexpr double kDivergedErrorM = 50.0;      // a vehicle this far off its reference is lost
constexpr double kDivergedRateRadps = 200.0;  // or spinning this fast

const char* kHeader =
    "step,t_s,id,p_x,p_y,p_z,v_x,v_y,v_z,q_w,q_x,q_y,q_z,w_x,w_y,w_z,"
    "pm_x,pm_y,pm_z,vm_x,vm_y,vm_z,qm_w,qm_x,qm_y,qm_z,wm_x,wm_y,wm_z,"
    "thrust_n,tau_x,tau_y,tau_z,ref_x,ref_y,ref_z,err_m,att_err_deg\n";

void append(std::string& b, double v) {
  // std::to_chars with a precision is specified to print exactly what
  // printf("%.9g") prints, at a fraction of its cost (the CSV is the sim's
  // hottest code at 1 kHz).
  char tmp[32];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp - 1, v, std::chars_format::general, 9);
  *r.ptr = ',';
  b.append(tmp, static_cast<std::size_t>(r.ptr + 1 - tmp));
}
void append_state(std::string& b, const core::VehicleState& s) {
  for (int i = 0; i < 3; ++i) append(b, s.p_w[i]);
  for (int i = 0; i < 3; ++i) append(b, s.v_w[i]);
  append(b, s.q_wb.w());
  append(b, s.q_wb.x());
  append(b, s.q_wb.y());
  append(b, s.q_wb.z());
  for (int i = 0; i < 3; ++i) append(b, s.omega_b[i]);
}
}  // namespace

Eigen::Vector3d ideal_thrust_axis(const plan::RefSample& ref) {
  const Eigen::Vector3d f = ref.a_w + Eigen::Vector3d(0.0, 0.0, core::kGravity);
  const double n = f.norm();
  return n > 1e-9 ? Eigen::Vector3d(f / n) : Eigen::Vector3d::UnitZ();
}

Recorder::Recorder(std::vector<plan::VehiclePlan> plans, const RecorderOptions& options)
    : plans_(std::move(plans)), options_(options), acc_(plans_.size()) {
  if (options_.log_every == 0) options_.log_every = 1;
  metrics_.vehicles.resize(plans_.size());
  for (std::size_t i = 0; i < plans_.size(); ++i) metrics_.vehicles[i].id = plans_[i].vehicle_id;
  if (!options_.csv_path.empty()) {
    csv_ = std::fopen(options_.csv_path.c_str(), "w");
    if (!csv_) throw std::runtime_error("cannot write " + options_.csv_path + " (check that the run directory is writable)");
    buffer_ = kHeader;
  }
  if (!options_.positions_path.empty()) {
    positions_ = std::fopen(options_.positions_path.c_str(), "wb");
    if (!positions_)
      throw std::runtime_error("cannot write " + options_.positions_path + " (check that the run directory is writable)");
  }
}

Recorder::~Recorder() {
  flush();
  if (csv_) std::fclose(csv_);
  if (positions_) std::fclose(positions_);
}

void Recorder::flush() {
  if (csv_ && !buffer_.empty()) {
    std::fwrite(buffer_.data(), 1, buffer_.size(), csv_);
    std::fflush(csv_);
    buffer_.clear();
  }
  if (positions_ && !positions_buffer_.empty()) {
    std::fwrite(positions_buffer_.data(), sizeof(double), positions_buffer_.size(), positions_);
    std::fflush(positions_);
    positions_buffer_.clear();
  }
}

double min_pairwise_distance(const std::vector<Eigen::Vector3d>& p, double below,
                             std::vector<std::pair<double, std::size_t>>& sweep) {
  const std::size_t n = p.size();
  double best = below;
  if (n <= 16) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) best = std::min(best, (p[i] - p[j]).norm());
  } else {
    // Sweep and prune along x: only pairs closer in x than the best so far.
    sweep.resize(n);
    for (std::size_t i = 0; i < n; ++i) sweep[i] = {p[i].x(), i};
    std::sort(sweep.begin(), sweep.end());
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n && sweep[b].first - sweep[a].first < best; ++b)
        best = std::min(best, (p[sweep[a].second] - p[sweep[b].second]).norm());
  }
  return best;
}

void Recorder::follow_target(const Eigen::Vector3d& planned_target_w) {
  planned_target_.assign(plans_.size(), planned_target_w);
  metrics_.target_moving = true;
}

void Recorder::revise(std::size_t i, plan::VehiclePlan plan, const Eigen::Vector3d& planned_target_w, double latency_s) {
  VehicleMetrics& m = metrics_.vehicles[i];
  ++m.plan_revisions;
  m.replan_latency_max_s = std::max(m.replan_latency_max_s, latency_s);
  metrics_.plan_revisions = std::max(metrics_.plan_revisions, plan.plan_id);
  plans_[i] = std::move(plan);
  if (!planned_target_.empty()) planned_target_[i] = planned_target_w;
}

void Recorder::update_separation(std::uint64_t k, const std::vector<core::VehicleState>& truth) {
  const std::size_t n = truth.size();
  p_.resize(n);
  for (std::size_t i = 0; i < n; ++i) p_[i] = truth[i].p_w;
  if (positions_)
    for (const Eigen::Vector3d& x : p_) positions_buffer_.insert(positions_buffer_.end(), {x.x(), x.y(), x.z()});
  if (n < 2) return;
  const double best = min_pairwise_distance(p_, metrics_.min_separation_m, sweep_);
  if (best < metrics_.min_separation_m) {
    metrics_.min_separation_m = best;
    metrics_.min_separation_t_s = static_cast<double>(k) * options_.dt_s;
  }
}

void Recorder::record(std::uint64_t k, const std::vector<core::VehicleState>& truth,
                      const std::vector<core::VehicleState>& measured, const std::vector<core::Command>& commands) {
  const double t = static_cast<double>(k) * options_.dt_s;
  const bool log = csv_ && (k % options_.log_every == 0);
  for (std::size_t i = 0; i < plans_.size(); ++i) {
    const plan::VehiclePlan& vp = plans_[i];
    VehicleMetrics& m = metrics_.vehicles[i];
    Acc& a = acc_[i];
    const core::VehicleState& x = truth[i];
    const plan::RefSample ref =
        vp.phases.empty() ? plan::RefSample{} : plan::sample(vp.phases[vp.active_phase(t)].orbit, t);
    const double err = (x.p_w - ref.p_w).norm();
    const Eigen::Vector3d b3 = x.q_wb * Eigen::Vector3d::UnitZ();

    if (k == 0) {
      m.initial_error_m = (x.p_w - vp.contact_w).norm();
      a.start_z = x.p_w.z();
    }
    const double t_b = vp.phases.empty() ? 0.0 : vp.phases.front().t_tbg_end_s;
    if (k == static_cast<std::uint64_t>(std::llround(t_b / options_.dt_s))) {
      m.arrival_error_m = (x.p_w - vp.contact_w).norm();
      if (!planned_target_.empty()) {
        const Eigen::Vector3d offset = target_true_ - planned_target_[i];
        m.arrival_error_true_m = (x.p_w - (vp.contact_w + offset)).norm();
        if (!m.removed) metrics_.target_estimate_error_m = offset.norm();
      }
      m.arrival_attitude_error_deg = core::attitude_angle(x.q_wb, core::quat_from_rpy(0.0, 0.0, vp.yaw_ref_rad)) * kRadToDeg;
    }
    if (t > vp.last_tbg_end_s()) {
      a.sum_sq_after += err * err;
      ++a.n_after;
      m.max_error_after_tb_m = std::max(m.max_error_after_tb_m, err);
    }
    if (t <= 1.0) m.takeoff_drop_m = std::max(m.takeoff_drop_m, a.start_z - x.p_w.z());
    m.thrust_min_n = std::min(m.thrust_min_n, commands[i].thrust_n);
    m.thrust_max_n = std::max(m.thrust_max_n, commands[i].thrust_n);
    a.min_b3_z = std::min(a.min_b3_z, b3.z());  // the largest tilt, as its cosine
    const Eigen::Vector2d h(b3.x(), b3.y());
    if (k == 0) {
      a.upright = b3.z() >= kUprightCos;
      a.exit_seen = false;  // an excursion under way at step 0 is not a flip
      a.reached_inverted = b3.z() <= kInvertedCos;
      a.last_h = h;
    } else if (a.upright) {
      if (b3.z() < kUprightCos) {  // leaves the upright cone
        a.upright = false;
        a.exit_seen = true;
        a.reached_inverted = b3.z() <= kInvertedCos;
        a.exit_h = h;
        a.last_h = h;
      }
    } else if (b3.z() >= kUprightCos) {  // back in the upright cone
      if (a.exit_seen && a.reached_inverted && a.exit_h.dot(a.last_h) < 0.0) ++m.full_flips;
      a.upright = true;
    } else {
      a.reached_inverted = a.reached_inverted || b3.z() <= kInvertedCos;
      a.last_h = h;
    }
    if (!m.diverged && (!x.p_w.allFinite() || !x.omega_b.allFinite() || err > kDivergedErrorM ||
                        x.omega_b.norm() > kDivergedRateRadps))
      m.diverged = true;

    if (log) {
      char head[64];
      const int n = std::snprintf(head, sizeof head, "%llu,%.9g,%u,", static_cast<unsigned long long>(k), t, vp.vehicle_id);
      buffer_.append(head, static_cast<std::size_t>(n));
      append_state(buffer_, x);
      append_state(buffer_, measured[i]);
      append(buffer_, commands[i].thrust_n);
      for (int j = 0; j < 3; ++j) append(buffer_, commands[i].torque_b[j]);
      for (int j = 0; j < 3; ++j) append(buffer_, ref.p_w[j]);
      append(buffer_, err);
      append(buffer_, std::acos(std::clamp(b3.dot(ideal_thrust_axis(ref)), -1.0, 1.0)) * kRadToDeg);
      buffer_.back() = '\n';
    }
  }
  bool any_removed = false;
  for (const VehicleMetrics& v : metrics_.vehicles) any_removed = any_removed || v.removed;
  if (any_removed) {
    present_.clear();
    for (std::size_t i = 0; i < truth.size(); ++i)
      if (!metrics_.vehicles[i].removed) present_.push_back(truth[i]);
    update_separation(k, present_);
  } else {
    update_separation(k, truth);
  }
  metrics_.steps = k + 1;
  metrics_.sim_s = t;
  if (buffer_.size() > (1u << 20) || positions_buffer_.size() > (1u << 17)) flush();
}

RunMetrics Recorder::finish() {
  flush();
  for (std::size_t i = 0; i < acc_.size(); ++i) {
    metrics_.vehicles[i].meeting_t_s = plans_[i].phases.empty() ? 0.0 : plans_[i].phases.front().t_tbg_end_s;
    metrics_.vehicles[i].max_tilt_deg = std::acos(std::clamp(acc_[i].min_b3_z, -1.0, 1.0)) * kRadToDeg;
    metrics_.vehicles[i].rms_error_after_tb_m =
        acc_[i].n_after ? std::sqrt(acc_[i].sum_sq_after / static_cast<double>(acc_[i].n_after)) : 0.0;
  }
  return metrics_;
}

bool meets(const RunMetrics& m, const SuccessCriteria& c, std::string* why) {
  auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  for (const VehicleMetrics& v : m.vehicles) {
    const std::string who = "vehicle " + std::to_string(v.id) + ": ";
    if (v.removed) continue;
    if (m.target_moving && !(v.arrival_error_true_m <= c.arrival_error_max_m))
      return fail(who + "arrival error to the target's true contact point " + std::to_string(v.arrival_error_true_m) +
                  " m above " + std::to_string(c.arrival_error_max_m));
    if (v.lost) return fail(who + "lost (" + v.lost_reason + ")");
    if (v.diverged) return fail(who + "diverged");
    if (!(v.arrival_error_m <= c.arrival_error_max_m))
      return fail(who + "arrival error " + std::to_string(v.arrival_error_m) + " m above " + std::to_string(c.arrival_error_max_m));
    if (v.initial_error_m > 0 && !(v.arrival_error_m / v.initial_error_m <= c.arrival_ratio_max))
      return fail(who + "e(t_b)/e0 above " + std::to_string(c.arrival_ratio_max));
    if (!(v.rms_error_after_tb_m <= c.rms_after_tb_max_m))
      return fail(who + "RMS error after t_b " + std::to_string(v.rms_error_after_tb_m) + " m above " + std::to_string(c.rms_after_tb_max_m));
    if (v.full_flips < c.min_full_flips)
      return fail(who + std::to_string(v.full_flips) + " full flips, fewer than " + std::to_string(c.min_full_flips));
  }
  std::size_t judged = 0;
  for (const VehicleMetrics& v : m.vehicles) judged += v.removed ? 0 : 1;
  if (!meets_separation(judged, m.min_separation_m, c.safety_distance_m, why)) return false;
  if (why) why->clear();
  return true;
}

bool meets_separation(std::size_t n, double min_separation_m, double safety_distance_m, std::string* why) {
  if (n > 1 && !(min_separation_m >= safety_distance_m)) {
    if (why) *why = "min separation " + std::to_string(min_separation_m) + " m below the safety distance";
    return false;
  }
  return true;
}

}  // namespace kairos::record
