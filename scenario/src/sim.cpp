#include "kairos/scenario/sim.hpp"

#include <Eigen/Eigenvalues>

#include "yaml_section.hpp"

namespace kairos::scenario {

namespace detail {

void check_replan_envelope(const SimScenario& s, double thrust_max_n, const std::string& whose) {
  // The re-plan's reference accelerates at most accel_max_mps2 (plan::min_tbg_window_s);
  // flown straight up that takes m (g + a) of thrust, the most any direction takes.
  if (!s.replans()) return;
  const double a = s.catch_mission.accel_max_mps2, m = s.airframe.mass_kg;
  const double need_n = m * (core::kGravity + a);
  if (need_n <= thrust_max_n) return;
  throw ScenarioError(s.path + ": mission.replan.accel_max_mps2: " + std::to_string(a) + " m/s^2 needs m (g + a) = " +
                      std::to_string(need_n) + " N of thrust at " + std::to_string(m) + " kg, more than " + whose + " = " +
                      std::to_string(thrust_max_n) + " N; lower it to at most " +
                      std::to_string(thrust_max_n / m - core::kGravity) + " m/s^2");
}

void parse_sim_sections(Section& top, SimScenario& s) {
  Section af = top.section("airframe");
  s.airframe.mass_kg = af.positive("mass_kg", s.airframe.mass_kg);
  s.airframe.inertia_kgm2 = af.mat3("inertia_kgm2", s.airframe.inertia_kgm2);
  {
    const Eigen::Matrix3d& J = s.airframe.inertia_kgm2;
    if ((J - J.transpose()).cwiseAbs().maxCoeff() > 1e-12)
      af.fail("inertia_kgm2", "must be symmetric (J(i,j) == J(j,i))");
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(J);
    if (es.eigenvalues().minCoeff() <= 0.0) af.fail("inertia_kgm2", "must be positive definite");
  }
  s.airframe.cop_offset_b_m = af.vec3("cop_offset_b_m", s.airframe.cop_offset_b_m);
  Section lim = af.section("limits");
  s.airframe.limits_enabled = lim.flag("enabled", false);
  s.airframe.thrust_min_n = lim.number("thrust_min_n", s.airframe.thrust_min_n, 0.0);
  s.airframe.thrust_max_n = lim.positive("thrust_max_n", s.airframe.thrust_max_n);
  s.airframe.torque_max_nm = lim.positive("torque_max_nm", s.airframe.torque_max_nm);
  lim.finish();
  s.airframe.motor_time_constant_s = af.number("motor_time_constant_s", 0.0, 0.0, 1.0);
  af.finish();
  if (s.airframe.limits_enabled) check_replan_envelope(s, s.airframe.thrust_max_n, "airframe.limits.thrust_max_n");

  Section dist = top.section("disturbance");
  s.disturbance.start_s = dist.number("start_s", s.disturbance.start_s, 0.0);
  s.disturbance.force_w_n = dist.vec3("force_w_n", s.disturbance.force_w_n);
  s.disturbance.force_amplitude_w_n = dist.vec3("force_amplitude_w_n", s.disturbance.force_amplitude_w_n);
  s.disturbance.torque_b_nm = dist.vec3("torque_b_nm", s.disturbance.torque_b_nm);
  s.disturbance.torque_amplitude_b_nm = dist.vec3("torque_amplitude_b_nm", s.disturbance.torque_amplitude_b_nm);
  s.disturbance.frequency_hz = dist.number("frequency_hz", 0.0, 0.0, 1000.0);
  dist.finish();

  Section noise = top.section("noise");
  s.noise.position_m = noise.number("position_m", 0.0, 0.0, 1.0);
  s.noise.velocity_mps = noise.number("velocity_mps", 0.0, 0.0, 10.0);
  s.noise.attitude_rad = noise.number("attitude_rad", 0.0, 0.0, 0.5);
  s.noise.rate_radps = noise.number("rate_radps", 0.0, 0.0, 10.0);
  noise.finish();
}

}  // namespace detail

SimScenario parse_sim(const std::string& text, const std::string& name) {
  SimScenario s;
  detail::parse_document(text, name, s, [&](detail::Section& top) { detail::parse_sim_sections(top, s); });
  return s;
}

SimScenario load_sim(const std::string& path) { return parse_sim(detail::read_file(path), path); }

world::WorldConfig world_config(const SimScenario& s, const std::vector<core::VehicleState>& initial, std::uint64_t seed) {
  world::WorldConfig w;
  w.dt_s = s.dt_s;
  w.seed = seed;
  w.disturbance = s.disturbance;
  w.noise = s.noise;
  for (const auto& x : initial) w.vehicles.push_back(world::VehicleSetup{s.airframe, x});
  if (s.mission == MissionType::kCatch && s.target.moving()) {
    world::TargetConfig& t = w.target;
    t.enabled = true;
    t.start_w = s.catch_mission.target_w;
    if (s.target.motion == TargetSpec::Motion::kDrift) {
      t.velocity_w_mps = s.target.velocity_w_mps;
      t.gust_psd_m2ps3 = s.target.gust_psd_m2ps3;
    }
    for (const auto& wp : s.target.path) t.path.push_back(world::TargetWaypoint{wp.t_s, wp.p_w});
    t.fix_stddev_m = s.target.fix_stddev_m;
    t.fix_every_steps = s.fix_every_steps();
    t.seed = s.target.seed;
  }
  return w;
}

}  // namespace kairos::scenario
