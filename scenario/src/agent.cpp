// The agent's view (agent.hpp): the `controller:` section of a scenario file
// -> control::ControllerConfig: `type` (smc_tbg | lee), the SMC's keys at the
// top of the section, Lee's in `controller.lee`. Units and meaning of every
// field: agent/control/include/kairos/control/*.hpp.
#include "kairos/scenario/agent.hpp"

#include <Eigen/Eigenvalues>

#include "yaml_section.hpp"

namespace kairos::scenario {
namespace detail {

namespace {
control::Switching switching(Section& s, control::Switching fallback) {
  const std::string v = s.choice("switching", fallback == control::Switching::kSign ? "sgn" : "sat", {"sgn", "sat"});
  return v == "sgn" ? control::Switching::kSign : control::Switching::kSaturation;
}

void parse_lee_section(Section& c, control::LeeParams& L) {
  Section lee = c.section("lee");
  L.mass_kg = lee.positive("mass_kg", L.mass_kg);
  L.inertia_kgm2 = lee.mat3("inertia_kgm2", L.inertia_kgm2);
  {
    const Eigen::Matrix3d& J = L.inertia_kgm2;
    if (J != J.transpose()) lee.fail("inertia_kgm2", "must be symmetric (J(i,j) == J(j,i))");
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(J, Eigen::EigenvaluesOnly);
    if (es.eigenvalues().minCoeff() <= 0.0) lee.fail("inertia_kgm2", "must be positive definite");
  }
  L.gravity_mps2 = lee.positive("gravity_mps2", L.gravity_mps2);
  L.kx = lee.vec3("kx", L.kx);
  L.kv = lee.vec3("kv", L.kv);
  L.ki = lee.vec3("ki", L.ki);
  L.kr = lee.vec3("kr", L.kr);
  L.kw = lee.vec3("kw", L.kw);
  if ((L.kx.array() <= 0).any() || (L.kv.array() <= 0).any()) lee.fail("kx", "kx and kv must be positive on every axis");
  if ((L.ki.array() < 0).any()) lee.fail("ki", "ki must be >= 0 on every axis (0: no integral)");
  if ((L.kr.array() <= 0).any() || (L.kw.array() <= 0).any()) lee.fail("kr", "kr and kw must be positive on every axis");
  L.integral_max_ms = lee.positive("integral_max_ms", L.integral_max_ms);
  L.thrust_max_n = lee.positive("thrust_max_n", L.thrust_max_n);
  L.torque_max_nm = lee.vec3("torque_max_nm", L.torque_max_nm);
  if ((L.torque_max_nm.array() <= 0).any()) lee.fail("torque_max_nm", "torque_max_nm must be positive on every axis");
  L.omega_d_max = lee.positive("omega_d_max", L.omega_d_max);
  lee.finish();
}
}  // namespace

void parse_controller_section(Section& top, control::ControllerConfig& cfg) {
  Section c = top.section("controller");
  cfg.type = *control::parse_controller_type(c.choice("type", "smc_tbg", {"smc_tbg", "lee"}));
  parse_lee_section(c, cfg.lee);
  control::ControllerParams& p = cfg.smc;
  const std::string preset = c.choice("preset", "catch", {"catch", "aggressive"});
  p = preset == "catch" ? control::catch_gains() : control::aggressive_gains();

  p.u_dot_source = c.choice("u_dot_source", p.u_dot_source == control::UDotSource::kPaperSwitching ? "paper" : "filtered",
                            {"filtered", "paper"}) == "paper"
                       ? control::UDotSource::kPaperSwitching
                       : control::UDotSource::kFilteredDerivative;
  p.thrust_mode = c.choice("thrust_mode", p.thrust_mode == control::ThrustMode::kProjected ? "projected" : "norm",
                           {"norm", "projected"}) == "projected"
                      ? control::ThrustMode::kProjected
                      : control::ThrustMode::kNorm;
  p.u_filter_hz = c.positive("u_filter_hz", p.u_filter_hz);
  p.u_filter_zeta = c.positive("u_filter_zeta", p.u_filter_zeta);
  p.direction_from_filtered_u = c.flag("direction_from_filtered_u", p.direction_from_filtered_u);

  Section pos = c.section("position");
  auto& P = p.position;
  P.kd = pos.vec3("kd", P.kd);
  P.alpha = pos.vec3("alpha", P.alpha);
  P.gamma = pos.vec3("gamma", P.gamma);
  if ((P.kd.array() <= 0).any() || (P.alpha.array() <= 0).any() || (P.gamma.array() <= 0).any())
    pos.fail("kd", "kd, alpha and gamma must be positive on every axis");
  P.k = pos.positive("k", P.k);
  P.switching = switching(pos, P.switching);
  P.phi = pos.positive("phi", P.phi);
  P.tbg_delta = pos.number("tbg_delta", P.tbg_delta, 1e-9, 0.5);
  P.tbg_epsilon = pos.number("tbg_epsilon", P.tbg_epsilon, 0.0, 1.0);
  P.zero_p = pos.number("zero_p", P.zero_p, 0.0);
  P.u_max_n = pos.positive("u_max_n", P.u_max_n);
  pos.finish();

  Section att = c.section("attitude");
  auto& A = p.attitude;
  A.kd = att.vec3("kd", A.kd);
  A.gamma = att.vec3("gamma", A.gamma);
  if ((A.kd.array() <= 0).any() || (A.gamma.array() <= 0).any())
    att.fail("kd", "kd and gamma must be positive on every axis");
  A.alpha = att.positive("alpha", A.alpha);
  A.k = att.positive("k", A.k);
  A.switching = switching(att, A.switching);
  A.phi = att.positive("phi", A.phi);
  A.tbg_s = att.number("tbg_s", A.tbg_s, 0.0, 100.0);
  A.tbg_delta = att.number("tbg_delta", A.tbg_delta, 1e-9, 0.5);
  A.tbg_epsilon = att.number("tbg_epsilon", A.tbg_epsilon, 0.0, 1.0);
  A.q0e_min = att.number("q0e_min", A.q0e_min, 1e-3, 1.0);
  A.zero_p = att.number("zero_p", A.zero_p, 0.0);
  A.torque_max_nm = att.vec3("torque_max_nm", A.torque_max_nm);
  if ((A.torque_max_nm.array() <= 0).any()) att.fail("torque_max_nm", "torque_max_nm must be positive on every axis");
  att.finish();

  Section des = c.section("desired");
  auto& D = p.desired;
  D.thrust_zero_n = des.number("thrust_zero_n", D.thrust_zero_n, 0.0);
  D.tilt_rate_max = des.positive("tilt_rate_max", D.tilt_rate_max);
  D.thrust_full_n = des.positive("thrust_full_n", D.thrust_full_n);
  D.heading_gain = des.number("heading_gain", D.heading_gain, 0.0);
  D.heading_rate_max = des.number("heading_rate_max", D.heading_rate_max, 0.0);
  D.upright_full = des.number("upright_full", D.upright_full, -1.0, 1.0);
  D.upright_none = des.number("upright_none", D.upright_none, -1.0, 1.0);
  if (!(D.upright_none < D.upright_full)) des.fail("upright_none", "must be below upright_full");
  des.finish();
  c.finish();
}

}  // namespace detail

AgentScenario parse_agent(const std::string& text, const std::string& name) {
  AgentScenario s;
  detail::parse_document(text, name, s, [&](detail::Section& top) { detail::parse_controller_section(top, s.controller); });
  return s;
}

AgentScenario load_agent(const std::string& path) { return parse_agent(detail::read_file(path), path); }

}  // namespace kairos::scenario
