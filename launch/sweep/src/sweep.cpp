#include "kairos/sweep/sweep.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "kairos/agent/pilot.hpp"
#include "kairos/core/random.hpp"
#include "kairos/record/recorder.hpp"
#include "kairos/sweep/command_delay.hpp"
#include "kairos/world/world.hpp"

namespace kairos::sweep {

namespace {
constexpr double kPi = 3.14159265358979323846;

std::string g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform numbers from xoshiro256** (kairos/core/random.hpp): the same cases
// on every standard library (std:: distributions are not portable).
class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : gen_(seed) {}
  /// In [lo, hi): the top 53 bits of one draw.
  double operator()(double lo = 0.0, double hi = 1.0) {
    return lo + (hi - lo) * static_cast<double>(gen_.next() >> 11) * 0x1.0p-53;
  }

 private:
  core::Xoshiro256 gen_;
};

// A point uniform in the ball of radius r (rejection from the cube).
Eigen::Vector3d in_ball(Uniform& rng, double r) {
  Eigen::Vector3d d;
  do {
    // One draw per statement: the order of a call's arguments is unspecified,
    // so Vector3d(rng(), rng(), rng()) could differ between compilers.
    // z, y, x is the order GCC used for that call, which the recorded sweeps drew.
    d.z() = rng(-1.0, 1.0);
    d.y() = rng(-1.0, 1.0);
    d.x() = rng(-1.0, 1.0);
  } while (d.squaredNorm() > 1.0);
  return r * d;
}

scenario::InitialCondition random_ic(Uniform& rng, const scenario::Scenario& s, const Eigen::Vector3d& centre) {
  scenario::InitialCondition ic;
  // Uniform in the 3 m ball around the centre, outside 0.5 m of it and above 0.2 m.
  for (int tries = 0;; ++tries) {
    if (tries == 100000)
      throw scenario::ScenarioError(s.path + ": sweep: no start within " + g(kPositionRadiusM) +
                                    " m of the spawn centre is above z = " + g(kMinAltitudeM) + " m");
    const Eigen::Vector3d d = in_ball(rng, kPositionRadiusM);
    ic.position_w_m = centre + d;
    if (d.norm() >= kPositionMinRadiusM && ic.position_w_m.z() >= kMinAltitudeM) break;
  }
  ic.velocity_w_mps = in_ball(rng, kVelocityMaxMps);
  // Tilt magnitude uniform in [0, tilt_max] about a uniform horizontal axis.
  const double tilt = s.spawn.tilt_max_deg * rng(), dir = 2.0 * kPi * rng();
  ic.roll_deg = tilt * std::cos(dir);
  ic.pitch_deg = tilt * std::sin(dir);
  ic.yaw_deg = s.spawn.yaw_max_deg * (2.0 * rng() - 1.0);
  ic.rates_b_radps = in_ball(rng, s.spawn.rate_max_radps);
  return ic;
}

double nan_max(double a, double b) { return std::isnan(a) ? b : std::max(a, b); }

nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
nlohmann::json vec(const Eigen::Vector3d& v) { return {num(v.x()), num(v.y()), num(v.z())}; }

}  // namespace

std::string diverged_definition() {
  char b[512];
  std::snprintf(b, sizeof b,
                "the first of: a non-finite true state or command; |omega| > %g rad/s; inside a TBG window, a "
                "position error to the reference above %g e0 + %g m (e0: the error when the window opened); after the "
                "last TBG window, a position error above %g m; the command at the safety envelope (thrust or torque "
                "saturated) for more than %g s in a row",
                kSpinRadps, kWindowGrowth, kWindowSlackM, kAfterWindowsErrorM, kSaturatedMaxS);
  return b;
}

std::string check(const Options& o) {
  if (o.cases < 4) return "--cases " + std::to_string(o.cases) + " is too few: the 4 envelope corners are always flown (use --cases 4 or more)";
  if (!(o.mass_spread >= 0.0 && o.mass_spread <= 0.9))
    return "--mass-spread " + g(o.mass_spread) + " is outside 0 .. 0.9 (the mass must stay positive)";
  if (!(o.inertia_spread >= 0.0 && o.inertia_spread <= 0.9))
    return "--inertia-spread " + g(o.inertia_spread) + " is outside 0 .. 0.9 (the inertia must stay positive definite)";
  return "";
}

std::string select_controller(scenario::Scenario& s, const std::string& name) {
  if (name.empty()) return "";  // the scenario's controller.type
  const auto type = control::parse_controller_type(name);
  if (!type) return "--controller '" + name + "' is not a controller of this build (use smc_tbg or lee)";
  s.controller.type = *type;
  return "";
}

Eigen::Vector3d spawn_centre(const scenario::Scenario& s) {
  if (s.mission == scenario::MissionType::kCatch || s.vehicles.empty()) return s.catch_mission.target_w;
  return s.vehicles.front().position_w_m;
}

Eigen::Matrix3d scale_principal_inertia(const Eigen::Matrix3d& j, const Eigen::Vector3d& scale) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(j);
  const Eigen::Matrix3d& r = es.eigenvectors();
  // J plus the change, so that a scale of 1 gives J back bit for bit.
  const Eigen::Vector3d change = es.eigenvalues().cwiseProduct(scale - Eigen::Vector3d::Ones());
  const Eigen::Matrix3d d = r * change.asDiagonal() * r.transpose();
  return j + 0.5 * (d + d.transpose());  // exactly symmetric
}

std::vector<Case> sample_cases(const scenario::Scenario& s, const Options& o) {
  Uniform rng(splitmix64(o.seed));
  const Eigen::Vector3d centre = spawn_centre(s);
  const double mlo = 1.0 - o.mass_spread, mhi = 1.0 + o.mass_spread;
  const double jlo = 1.0 - o.inertia_spread, jhi = 1.0 + o.inertia_spread;
  struct Corner {
    const char* kind;
    double m, j;
  };
  const Corner corners[4] = {{"corner: mass low x inertia high", mlo, jhi},
                             {"corner: mass high x inertia low", mhi, jlo},
                             {"corner: mass low x inertia low", mlo, jlo},
                             {"corner: mass high x inertia high", mhi, jhi}};
  std::vector<Case> out(o.cases);
  for (std::size_t i = 0; i < o.cases; ++i) {
    Case& c = out[i];
    c.index = i;
    c.ic = random_ic(rng, s, centre);
    if (i < 4) {
      c.kind = corners[i].kind;
      c.mass_scale = corners[i].m;
      c.inertia_scale = Eigen::Vector3d::Constant(corners[i].j);
    } else {
      c.kind = "random";
      auto scale = [&](double spread) { return 1.0 + spread * (2.0 * rng() - 1.0); };
      c.mass_scale = scale(o.mass_spread);
      c.inertia_scale.x() = scale(o.inertia_spread);
      c.inertia_scale.y() = scale(o.inertia_spread);
      c.inertia_scale.z() = scale(o.inertia_spread);
    }
    c.noise_seed = splitmix64(o.seed ^ splitmix64(i + 1));
  }
  return out;
}

CaseResult run_case(const scenario::Scenario& scen, const Case& c, const Options& o) {
  scenario::Scenario s = scen;
  s.vehicles = {c.ic};
  const auto initial = scenario::initial_states(s, 1, c.noise_seed);
  const plan::PlanResult plans = scenario::make_plans(s, initial);
  world::WorldConfig wc = scenario::world_config(s, initial, c.noise_seed);
  dynamics::AirframeParams& af = wc.vehicles[0].airframe;
  af.mass_kg *= c.mass_scale;
  af.inertia_kgm2 = scale_principal_inertia(af.inertia_kgm2, c.inertia_scale);
  world::World world(wc);
  const plan::VehiclePlan& vp = plans.vehicles[0];
  agent::Pilot pilot(s.controller, vp);
  record::RecorderOptions ro;  // no CSV: figures only
  ro.dt_s = s.dt_s;
  record::Recorder recorder(plans.vehicles, ro);
  CommandDelay delay(1, o.delay_steps);

  CaseResult r;
  const double t_last = vp.last_tbg_end_s();
  const std::uint64_t steps = scenario::last_step(s);
  std::vector<core::VehicleState> truth(1);
  std::vector<core::Command> cmd(1);
  std::uint32_t phase = 0;
  double e0 = 0.0, saturated_run_s = 0.0;
  auto diverge = [&](double t, const std::string& why) {
    r.diverged = true;
    r.why = why;
    r.diverged_at_s = t;
  };
  for (std::uint64_t k = 0; k <= steps && !r.diverged; ++k) {
    const double t = world.time_s();
    const auto& measured = world.measure();
    cmd[0] = pilot.update(t, s.dt_s, measured[0]);
    truth[0] = world.truth(0);
    recorder.record(k, truth, measured, cmd);

    const core::VehicleState& x = truth[0];
    const control::Reference ref = agent::Pilot::reference_at(vp, t);
    const double err = (x.p_w - ref.p_w).norm();
    if (k == 0 || ref.phase != phase) {
      phase = ref.phase;
      e0 = err;
    }
    const double w = x.omega_b.norm();
    r.peak_thrust_n = std::max(r.peak_thrust_n, cmd[0].thrust_n);
    r.peak_torque_nm = std::max(r.peak_torque_nm, cmd[0].torque_b.cwiseAbs().maxCoeff());
    r.max_rate_radps = std::max(r.max_rate_radps, w);
    if (t >= s.t_b_s()) r.max_error_after_tb_m = nan_max(r.max_error_after_tb_m, err);
    if (pilot.controller().saturated()) {
      r.saturated_s += s.dt_s;
      saturated_run_s += s.dt_s;
    } else {
      saturated_run_s = 0.0;
    }
    char why[160];
    if (!x.p_w.allFinite() || !x.v_w.allFinite() || !x.q_wb.coeffs().allFinite() || !x.omega_b.allFinite() ||
        !core::is_finite(cmd[0])) {
      diverge(t, "non-finite state or command");
    } else if (w > kSpinRadps) {
      std::snprintf(why, sizeof why, "spin: |omega| %.1f rad/s above %g", w, kSpinRadps);
      diverge(t, why);
    } else if (t <= t_last && err > kWindowGrowth * e0 + kWindowSlackM) {
      std::snprintf(why, sizeof why, "in TBG window %u: error %.3f m above %g x %.3f + %g m", phase, err, kWindowGrowth, e0,
                    kWindowSlackM);
      diverge(t, why);
    } else if (t > t_last && err > kAfterWindowsErrorM) {
      std::snprintf(why, sizeof why, "after the last TBG window: error %.3f m above %g m", err, kAfterWindowsErrorM);
      diverge(t, why);
    } else if (saturated_run_s > kSaturatedMaxS) {
      std::snprintf(why, sizeof why, "at the safety envelope for more than %g s", kSaturatedMaxS);
      diverge(t, why);
    }
    if (k < steps && !r.diverged) world.step(delay.apply(cmd));
  }
  const record::RunMetrics m = recorder.finish();
  const record::VehicleMetrics& v = m.vehicles[0];
  if (std::isfinite(v.arrival_error_m)) r.e_tb_m = v.arrival_error_m;
  if (!r.diverged) r.rms_after_tb_m = v.rms_error_after_tb_m;
  if (r.diverged) {
    r.criteria_failure = "diverged: " + r.why;
  } else {
    r.criteria_met = record::meets(m, s.success, &r.criteria_failure);
  }
  return r;
}

Summary summarize(const std::vector<CaseResult>& results) {
  Summary sum;
  sum.cases = results.size();
  for (std::size_t i = 0; i < results.size(); ++i) {
    const CaseResult& r = results[i];
    if (r.diverged) ++sum.diverged;
    if (!r.criteria_met) ++sum.criteria_failed;
    if (r.diverged) continue;
    if (std::isnan(sum.worst_e_tb_m) || r.e_tb_m > sum.worst_e_tb_m) {
      sum.worst_e_tb_m = r.e_tb_m;
      sum.worst_e_tb_case = i;
    }
    if (std::isnan(sum.worst_rms_after_tb_m) || r.rms_after_tb_m > sum.worst_rms_after_tb_m) {
      sum.worst_rms_after_tb_m = r.rms_after_tb_m;
      sum.worst_rms_case = i;
    }
  }
  return sum;
}

std::string to_json(const scenario::Scenario& s, const Options& o, const std::vector<Case>& cases,
                    const std::vector<CaseResult>& results) {
  using nlohmann::json;
  json doc;
  doc["scenario"] = s.name;
  doc["controller"] = control::to_string(s.controller.type);
  doc["options"] = {{"cases", o.cases},
                    {"seed", o.seed},
                    {"mass_spread", o.mass_spread},
                    {"inertia_spread", o.inertia_spread},
                    {"delay_steps", o.delay_steps}};
  doc["definitions"] = {
      {"case", "one vehicle flying the scenario's mission, disturbance, sensor noise and duration in process"},
      {"initial_condition",
       "position uniform within " + g(kPositionRadiusM) + " m of the spawn centre, at least " +
           g(kPositionMinRadiusM) + " m from it and above z = " + g(kMinAltitudeM) +
           " m; velocity uniform in the " + g(kVelocityMaxMps) +
           " m/s ball; tilt uniform up to spawn.tilt_max_deg about a random horizontal axis; yaw uniform within "
           "+-spawn.yaw_max_deg; body rates uniform in the spawn.rate_max_radps ball"},
      {"plant", "mass x mass_scale; each principal moment of inertia x its inertia_scale (ascending moments), "
                "independently, principal axes kept"},
      {"e_tb_m", "|p(t_b) - contact point|, true state"},
      {"rms_after_tb_m", "RMS position error to the reference after the last TBG window, true state"},
      {"peak_torque_nm", "largest commanded |tau_i| over the three body axes"},
      {"diverged", diverged_definition()},
      {"criteria_met", "not diverged and the scenario's success section met"}};
  doc["spawn_centre_w_m"] = vec(spawn_centre(s));
  json arr = json::array();
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const CaseResult& r = results[i];
    json j;
    j["index"] = c.index;
    j["kind"] = c.kind;
    j["mass_scale"] = c.mass_scale;
    j["inertia_scale"] = vec(c.inertia_scale);
    j["noise_seed"] = c.noise_seed;
    j["initial"] = {{"position_w_m", vec(c.ic.position_w_m)},
                    {"velocity_w_mps", vec(c.ic.velocity_w_mps)},
                    {"roll_deg", c.ic.roll_deg},
                    {"pitch_deg", c.ic.pitch_deg},
                    {"yaw_deg", c.ic.yaw_deg},
                    {"rates_b_radps", vec(c.ic.rates_b_radps)}};
    j["e_tb_m"] = num(r.e_tb_m);
    j["rms_after_tb_m"] = num(r.rms_after_tb_m);
    j["max_error_after_tb_m"] = num(r.max_error_after_tb_m);
    j["peak_thrust_n"] = num(r.peak_thrust_n);
    j["peak_torque_nm"] = num(r.peak_torque_nm);
    j["saturated_s"] = r.saturated_s;
    j["max_rate_radps"] = num(r.max_rate_radps);
    j["diverged"] = r.diverged;
    j["why"] = r.why;
    j["diverged_at_s"] = num(r.diverged_at_s);
    j["criteria_met"] = r.criteria_met;
    j["criteria_failure"] = r.criteria_failure;
    arr.push_back(std::move(j));
  }
  doc["cases"] = std::move(arr);
  const Summary sum = summarize(results);
  doc["summary"] = {{"cases", sum.cases},
                    {"diverged", sum.diverged},
                    {"criteria_failed", sum.criteria_failed},
                    {"passed", sum.passed()},
                    {"worst_e_tb_m", num(sum.worst_e_tb_m)},
                    {"worst_e_tb_case", std::isnan(sum.worst_e_tb_m) ? json(nullptr) : json(sum.worst_e_tb_case)},
                    {"worst_rms_after_tb_m", num(sum.worst_rms_after_tb_m)},
                    {"worst_rms_case", std::isnan(sum.worst_rms_after_tb_m) ? json(nullptr) : json(sum.worst_rms_case)},
                    {"worst_over", "the cases that did not diverge"}};
  return doc.dump(2) + "\n";
}

}  // namespace kairos::sweep
