#include "kairos/scenario/core.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "kairos/core/quaternion.hpp"
#include "yaml_section.hpp"

namespace kairos::scenario {

namespace {
// A message quotes keys and values from the file: no control character may
// split it over lines.
std::string one_line(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  return s;
}
}  // namespace

ScenarioError::ScenarioError(const std::string& what) : std::runtime_error(one_line(what)) {}

using detail::Section;

namespace {
constexpr double kDegToRad = 0.017453292519943295769236907684886;

std::string stem(const std::string& path) {
  std::string s = path.substr(path.find_last_of('/') == std::string::npos ? 0 : path.find_last_of('/') + 1);
  const auto dot = s.find_last_of('.');
  return dot == std::string::npos ? s : s.substr(0, dot);
}

// The top-level sections that belong to one view only (sim.hpp, agent.hpp).
constexpr const char* kViewSections[] = {"airframe", "disturbance", "noise", "controller"};

plan::OrbitSpec parse_orbit(Section o) {
  plan::OrbitSpec s;
  s.center_w = o.vec3("center_w_m", s.center_w);
  s.axis_a_w = o.vec3("axis_a_w", s.axis_a_w);
  s.axis_b_w = o.vec3("axis_b_w", s.axis_b_w);
  if (std::fabs(s.axis_a_w.norm() - 1.0) > 1e-9 || std::fabs(s.axis_b_w.norm() - 1.0) > 1e-9 ||
      std::fabs(s.axis_a_w.dot(s.axis_b_w)) > 1e-9)
    o.fail("axis_a_w", "axis_a_w and axis_b_w must be orthogonal unit vectors (e.g. [1,0,0] and [0,1,0])");
  s.radius_m = o.number("radius_m", 0.0, 0.0);
  s.radius_rate_mps = o.number("radius_rate_mps", 0.0);
  s.rate_radps = o.number("rate_radps", 0.0);
  s.phase0_rad = o.number("phase0_deg", 0.0) * kDegToRad;
  s.climb_mps = o.number("climb_mps", 0.0);
  s.t_ref_s = o.number("t_ref_s", 0.0);
  s.turns = o.number("turns", 0.0, 0.0);
  s.ramp_s = o.number("ramp_s", 0.0, 0.0);
  if (s.turns > 0 && s.rate_radps != 0.0 && s.ramp_s >= 2.0 * 3.14159265358979 * s.turns / std::fabs(s.rate_radps))
    o.fail("ramp_s", "ramp longer than the whole manoeuvre; shorten ramp_s or raise rate_radps");
  o.finish();
  return s;
}

}  // namespace

double Core::t_b_s() const { return mission == MissionType::kCatch ? catch_mission.t_b_s : track_mission.t_b_s; }

std::uint64_t Core::fix_every_steps() const {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(1.0 / (target.fix_rate_hz * dt_s))));
}

std::uint64_t Core::replan_every_steps() const {
  if (!(replan.rate_hz > 0.0)) return 0;
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(1.0 / (replan.rate_hz * dt_s))));
}

bool Core::replans() const {
  return mission == MissionType::kCatch && (target.moving() || !faults.empty() || !joins.empty());
}

namespace detail {

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ScenarioError(path + ": cannot read the scenario file (check the path; examples are in scenarios/)");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void parse_document(const std::string& text, const std::string& name, Core& s,
                    const std::function<void(Section& top)>& view) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(name + ": not valid YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
  if (!root || root.IsNull()) throw ScenarioError(name + ": file is empty; start from scenarios/catch.yaml");
  Section top(root, "", name);
  s.name = stem(name);
  s.path = name;
  s.description = top.text("description", "");

  Section sim = top.section("sim");
  s.dt_s = sim.number("dt_s", s.dt_s, 1e-5, 0.1);
  s.duration_s = sim.positive("duration_s", s.duration_s);
  s.seed = sim.integer("seed", s.seed, 0, ~0ull);
  s.log_hz = sim.number("log_hz", s.log_hz, 1e-3, 1e6);
  sim.finish();

  Section mis = top.section("mission");
  const std::string type = mis.choice("type", "catch", {"catch", "track"});
  if (type == "catch") {
    s.mission = MissionType::kCatch;
    plan::CatchMission& m = s.catch_mission;
    m.target_w = mis.vec3("target_w_m", m.target_w);
    m.t0_s = mis.number("t0_s", m.t0_s, 0.0);
    m.t_b_s = mis.positive("t_b_s", m.t_b_s);
    if (!(m.t_b_s > m.t0_s)) mis.fail("t_b_s", "must be after t0_s");
    m.ring_radius_m = mis.number("ring_radius_m", m.ring_radius_m, 0.0);
    m.safety_distance_m = mis.number("safety_distance_m", m.safety_distance_m, 0.0);
    m.spacing_margin = mis.number("spacing_margin", m.spacing_margin, 1.0, 10.0);
    m.ring_phase_rad = mis.number("ring_phase_deg", 180.0) * kDegToRad;
    m.yaw_ref_rad = mis.number("yaw_ref_deg", 0.0, -360.0, 360.0) * kDegToRad;
    Section c = mis.section("circle");
    m.circle_after = c.flag("enabled", m.circle_after);
    m.circle_radius_m = c.number("radius_m", m.circle_radius_m, 0.0);
    m.circle_rate_radps = c.number("rate_radps", m.circle_rate_radps);
    m.circle_capture_s = c.positive("capture_s", m.circle_capture_s);
    c.finish();
    Section rp = mis.section("replan");
    s.replan.rate_hz = rp.number("rate_hz", s.replan.rate_hz, 0.0, 1.0 / s.dt_s);
    s.replan.freeze_s = rp.number("freeze_s", s.replan.freeze_s, 0.0, m.t_b_s - m.t0_s);
    m.accel_max_mps2 = rp.positive("accel_max_mps2", m.accel_max_mps2);
    rp.finish();
  } else {
    s.mission = MissionType::kTrack;
    plan::TrackMission& m = s.track_mission;
    m.orbit = parse_orbit(mis.section("orbit"));
    m.t0_s = mis.number("t0_s", m.t0_s, 0.0);
    m.t_b_s = mis.positive("t_b_s", m.t_b_s);
    if (!(m.t_b_s > m.t0_s)) mis.fail("t_b_s", "must be after t0_s");
    m.yaw_ref_rad = mis.number("yaw_ref_deg", 0.0, -360.0, 360.0) * kDegToRad;
    m.formation_offset_w = mis.vec3("formation_offset_w_m", m.formation_offset_w);
  }
  mis.finish();
  if (s.t_b_s() > s.duration_s)
    throw ScenarioError(name + ": mission.t_b_s (" + std::to_string(s.t_b_s()) + ") is after sim.duration_s; raise duration_s");

  if (top.has("target")) {
    Section tg = top.section("target");
    if (s.mission != MissionType::kCatch) tg.fail("motion", "a target moves only in a catch mission; remove the target section");
    TargetSpec& t = s.target;
    const std::string motion = tg.choice("motion", "still", {"still", "drift", "path"});
    t.motion = motion == "drift" ? TargetSpec::Motion::kDrift
               : motion == "path" ? TargetSpec::Motion::kPath
                                  : TargetSpec::Motion::kStill;
    t.velocity_w_mps = tg.vec3("velocity_w_mps", t.velocity_w_mps);
    if (t.velocity_w_mps.norm() > 5.0) tg.fail("velocity_w_mps", "a balloon drifts at most 5 m/s; lower it");
    t.gust_psd_m2ps3 = tg.number("gust_psd_m2ps3", t.gust_psd_m2ps3, 0.0, 1.0);
    if (t.motion != TargetSpec::Motion::kDrift && (t.velocity_w_mps.norm() > 0 || t.gust_psd_m2ps3 > 0))
      tg.fail("velocity_w_mps", "velocity and gusts apply to motion: drift only; set motion: drift or remove them");
    t.seed = tg.integer("seed", s.seed, 0, ~0ull);
    for (Section w : tg.list("path")) {
      TargetSpec::Waypoint wp;
      wp.t_s = w.number("t_s", 0.0, 0.0, s.duration_s);
      wp.p_w = w.vec3("position_w_m", s.catch_mission.target_w);
      if (!t.path.empty() && !(wp.t_s > t.path.back().t_s)) w.fail("t_s", "waypoint times must increase");
      w.finish();
      t.path.push_back(wp);
    }
    if ((t.motion == TargetSpec::Motion::kPath) != !t.path.empty())
      tg.fail("path", "motion: path needs a path of waypoints (t_s, position_w_m) and only it has one");
    Section fx = tg.section("measurement");
    t.fix_stddev_m = fx.number("noise_m", t.fix_stddev_m, 0.0, 1.0);
    t.fix_rate_hz = fx.number("rate_hz", t.fix_rate_hz, 0.1, 1.0 / s.dt_s);
    fx.finish();
    tg.finish();
  }

  for (Section f : top.list("faults")) {
    Fault ft;
    ft.vehicle = static_cast<std::uint32_t>(f.integer("vehicle", 0, 0, 99999));
    ft.lost_at_s = f.number("lost_at_s", 0.0, 0.0, s.duration_s);
    if (s.mission != MissionType::kCatch) f.fail("vehicle", "faults are re-planned in catch missions only; remove the faults section");
    f.finish();
    s.faults.push_back(ft);
  }

  for (Section j : top.list("joins")) {
    if (s.mission != MissionType::kCatch) j.fail("vehicle", "joins are re-planned in catch missions only; remove the joins section");
    Join jn;
    jn.vehicle = static_cast<std::uint32_t>(j.integer("vehicle", 0, 0, 99999));
    const double t0 = s.catch_mission.t0_s, tb = s.catch_mission.t_b_s;
    jn.at_s = j.number("at_s", t0, t0, tb);
    if (!(jn.at_s > t0)) j.fail("at_s", "a vehicle joining at t0 is in the team from the start; remove it from joins or join later");
    if (!(jn.at_s < tb)) j.fail("at_s", "the catch is over at t_b; join before mission.t_b_s");
    for (const Join& o : s.joins)
      if (o.vehicle == jn.vehicle) j.fail("vehicle", "vehicle " + std::to_string(jn.vehicle) + " joins twice; keep one entry");
    for (const Fault& f : s.faults)
      if (f.vehicle == jn.vehicle)
        j.fail("vehicle", "vehicle " + std::to_string(jn.vehicle) + " is also lost in faults; a vehicle either joins or is lost");
    j.finish();
    s.joins.push_back(jn);
  }

  for (Section v : top.list("vehicles")) {
    InitialCondition ic;
    ic.position_w_m = v.vec3("position_w_m", ic.position_w_m);
    ic.velocity_w_mps = v.vec3("velocity_w_mps", ic.velocity_w_mps);
    ic.roll_deg = v.number("roll_deg", 0.0, -180.0, 180.0);
    ic.pitch_deg = v.number("pitch_deg", 0.0, -90.0, 90.0);
    ic.yaw_deg = v.number("yaw_deg", 0.0, -180.0, 180.0);
    ic.rates_b_radps = v.vec3("rates_b_radps", ic.rates_b_radps);
    v.finish();
    s.vehicles.push_back(ic);
  }
  s.default_agents = top.integer("agents", s.vehicles.empty() ? 1 : s.vehicles.size(), 1, 100000);

  Section sp = top.section("spawn");
  s.spawn.ring_gap_min_m = sp.number("ring_gap_min_m", s.spawn.ring_gap_min_m, 0.0);
  s.spawn.ring_gap_max_m = sp.number("ring_gap_max_m", s.spawn.ring_gap_max_m, s.spawn.ring_gap_min_m);
  s.spawn.altitude_jitter_m = sp.number("altitude_jitter_m", s.spawn.altitude_jitter_m, 0.0);
  s.spawn.tilt_max_deg = sp.number("tilt_max_deg", s.spawn.tilt_max_deg, 0.0, 60.0);
  s.spawn.yaw_max_deg = sp.number("yaw_max_deg", s.spawn.yaw_max_deg, 0.0, 180.0);
  s.spawn.rate_max_radps = sp.number("rate_max_radps", s.spawn.rate_max_radps, 0.0);
  sp.finish();

  Section su = top.section("success");
  s.success.arrival_error_max_m = su.number("arrival_error_max_m", record::kUnlimited, 0.0);
  s.success.arrival_ratio_max = su.number("arrival_ratio_max", record::kUnlimited, 0.0);
  s.success.rms_after_tb_max_m = su.number("rms_after_tb_max_m", record::kUnlimited, 0.0);
  s.success.min_full_flips = static_cast<int>(su.integer("min_full_flips", 0, 0, 1000));
  s.success.safety_distance_m =
      su.flag("check_separation", true) && s.mission == MissionType::kCatch ? s.catch_mission.safety_distance_m : 0.0;
  su.finish();

  if (view) view(top);
  for (const char* k : kViewSections) top.skip(k);
  top.finish();
}

}  // namespace detail

Core parse_core(const std::string& text, const std::string& name) {
  Core s;
  detail::parse_document(text, name, s, nullptr);
  return s;
}

Core load_core(const std::string& path) { return parse_core(detail::read_file(path), path); }

std::vector<core::VehicleState> initial_states(const Core& s, std::size_t n, std::uint64_t seed) {
  std::vector<core::VehicleState> out(n);
  auto from_ic = [](const InitialCondition& ic) {
    core::VehicleState x;
    x.p_w = ic.position_w_m;
    x.v_w = ic.velocity_w_mps;
    x.q_wb = core::quat_from_rpy(ic.roll_deg * kDegToRad, ic.pitch_deg * kDegToRad, ic.yaw_deg * kDegToRad);
    x.omega_b = ic.rates_b_radps;
    return x;
  };
  if (n <= s.vehicles.size()) {
    for (std::size_t i = 0; i < n; ++i) out[i] = from_ic(s.vehicles[i]);
    return out;
  }
  if (s.mission == MissionType::kTrack) {
    // Track missions: every vehicle starts where the first listed one does,
    // shifted like its orbit by i * formation_offset.
    const InitialCondition base = s.vehicles.empty() ? InitialCondition{} : s.vehicles.front();
    for (std::size_t i = 0; i < n; ++i) {
      InitialCondition ic = base;
      ic.position_w_m += static_cast<double>(i) * s.track_mission.formation_offset_w;
      out[i] = from_ic(ic);
    }
    return out;
  }
  // Spawn on an annulus outside the contact ring (catch) or around the first
  // listed start (track), one angular slot per vehicle: slots are at least the
  // ring's chord apart, so starts keep the spacing CAPT needs.
  std::mt19937_64 rng(seed ^ 0x5eedULL);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto u = [&](double lo, double hi) { return lo + (hi - lo) * U(rng); };
  const plan::CatchMission& m = s.catch_mission;
  const Eigen::Vector3d center = m.target_w;
  const double r0 = plan::ring_radius_for(n, m.ring_radius_m, m.spacing_margin * m.safety_distance_m);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * static_cast<double>(i) / static_cast<double>(n);
    const double r = r0 + u(s.spawn.ring_gap_min_m, s.spawn.ring_gap_max_m);
    InitialCondition ic;
    ic.position_w_m = center + Eigen::Vector3d(r * std::cos(a), r * std::sin(a),
                                               u(-s.spawn.altitude_jitter_m, s.spawn.altitude_jitter_m));
    const double tilt = u(0.0, s.spawn.tilt_max_deg), dir = u(0.0, 360.0) * kDegToRad;
    ic.roll_deg = tilt * std::cos(dir);
    ic.pitch_deg = tilt * std::sin(dir);
    ic.yaw_deg = u(-s.spawn.yaw_max_deg, s.spawn.yaw_max_deg);
    ic.rates_b_radps = Eigen::Vector3d(u(-1, 1), u(-1, 1), u(-1, 1)) * (s.spawn.rate_max_radps / std::sqrt(3.0));
    out[i] = from_ic(ic);
  }
  return out;
}

std::vector<Fault> faults_for(const Core& s, std::size_t n) {
  for (const Fault& f : s.faults)
    if (f.vehicle >= n)
      throw ScenarioError(s.path + ": faults: vehicle " + std::to_string(f.vehicle) + " does not exist in a run of " +
                          std::to_string(n) + " vehicles; run more agents or lower the id");
  return s.faults;
}

std::vector<Join> joins_for(const Core& s, std::size_t n) {
  for (const Join& j : s.joins)
    if (j.vehicle >= n)
      throw ScenarioError(s.path + ": joins: vehicle " + std::to_string(j.vehicle) + " does not exist in a run of " +
                          std::to_string(n) + " vehicles; run more agents or lower the id");
  if (!s.joins.empty() && s.joins.size() >= n)
    throw ScenarioError(s.path + ": joins: every one of the " + std::to_string(n) +
                        " vehicles joins late; at least one must fly the catch from t0 (run more agents)");
  return s.joins;
}

std::vector<std::uint32_t> joining_ids(const Core& s, std::size_t n) {
  std::vector<std::uint32_t> ids;
  for (const Join& j : joins_for(s, n)) ids.push_back(j.vehicle);
  return ids;
}

plan::PlanResult make_plans(const Core& s, const std::vector<core::VehicleState>& initial) {
  try {
    if (s.mission == MissionType::kCatch) {
      std::vector<Eigen::Vector3d> starts;
      for (const auto& x : initial) starts.push_back(x.p_w);
      return plan::plan_catch(s.catch_mission, starts, joining_ids(s, initial.size()));
    }
    return plan::plan_track(s.track_mission, initial.size());
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(s.path + ": mission: " + e.what());
  }
}

plan::ReplannerConfig replanner_config(const Core& s) {
  plan::ReplannerConfig c;
  c.mission = s.catch_mission;
  c.estimator.accel_psd_m2ps3 = std::max(s.target.gust_psd_m2ps3, 1e-6);
  c.estimator.fix_stddev_m = std::max(s.target.fix_stddev_m, 1e-4);
  c.dt_s = s.dt_s;
  c.every_steps = s.replan_every_steps();
  c.freeze_s = s.replan.freeze_s;
  return c;
}

std::uint64_t step_at(const Core& s, double t_s) { return static_cast<std::uint64_t>(std::llround(t_s / s.dt_s)); }

std::uint64_t last_step(const Core& s) { return step_at(s, s.duration_s); }

std::uint64_t log_every(const Core& s, double log_hz, std::size_t agents) {
  double hz = log_hz > 0 ? log_hz : s.log_hz;
  if (log_hz <= 0 && agents > 16) hz = std::min(hz, 100.0);
  if (log_hz <= 0 && agents > 100) hz = std::min(hz, 2.0);
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(1.0 / (hz * s.dt_s))));
}

}  // namespace kairos::scenario
