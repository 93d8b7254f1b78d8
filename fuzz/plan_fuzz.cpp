// Fuzz target: plan evaluation. A VehiclePlan of 0-6 phases with arbitrary
// values (as a plan arrives from the wire: unsorted, non-finite, huge, empty)
// evaluated at arbitrary times: VehiclePlan::active_phase, plan::sample,
// agent::Pilot::reference_at and a few Pilot::update steps. Properties:
//  * active_phase is the last phase started at t (0 before the first);
//  * with moderate finite inputs (|x| <= 1e4, nonzero |x| >= 1e-3) the
//    reference is finite;
//  * for a finite-turn orbit in the e_x/e_y plane whose ramps fit in the
//    manoeuvre, the angular rate never exceeds rate_radps (the smoothstep
//    ramps stay in [0, 1]).
#include <cmath>
#include <vector>

#include "fuzz_input.hpp"
#include "kairos/agent/pilot.hpp"
#include "kairos/plan/trajectory.hpp"

namespace {
using namespace kairos;
constexpr const char* kTarget = "fuzz_plan";
constexpr double kTwoPi = 6.283185307179586476925286766559;

bool moderate(double v) { return std::isfinite(v) && std::fabs(v) <= 1e4 && (v == 0.0 || std::fabs(v) >= 1e-3); }
bool moderate(const Eigen::Vector3d& v) { return moderate(v[0]) && moderate(v[1]) && moderate(v[2]); }

plan::OrbitSpec orbit(fuzz::Input& in, bool planar) {
  plan::OrbitSpec o;
  o.center_w = {in.real(), in.real(), in.real()};
  if (!planar) {
    o.axis_a_w = {in.real(), in.real(), in.real()};
    o.axis_b_w = {in.real(), in.real(), in.real()};
  }
  o.radius_m = in.real();
  o.radius_rate_mps = in.real();
  o.rate_radps = in.real();
  o.phase0_rad = in.real();
  o.climb_mps = in.real();
  o.t_ref_s = in.real();
  o.turns = in.real();
  o.ramp_s = in.real();
  return o;
}

bool moderate(const plan::OrbitSpec& o) {
  return moderate(o.center_w) && moderate(o.axis_a_w) && moderate(o.axis_b_w) && moderate(o.radius_m) &&
         moderate(o.radius_rate_mps) && moderate(o.rate_radps) && moderate(o.phase0_rad) && moderate(o.climb_mps) &&
         moderate(o.t_ref_s) && moderate(o.turns) && moderate(o.ramp_s);
}

void check_sample(const plan::OrbitSpec& o, double t, bool planar) {
  const plan::RefSample s = plan::sample(o, t);
  const bool finite_in = moderate(o) && moderate(t);
  if (finite_in && !(s.p_w.allFinite() && s.v_w.allFinite() && s.a_w.allFinite()))
    fuzz::fail(kTarget, "non-finite reference from moderate finite inputs");
  if (planar && finite_in && o.turns > 0.0 && o.rate_radps != 0.0 && o.ramp_s >= 0.0 &&
      o.ramp_s <= kTwoPi * o.turns / std::fabs(o.rate_radps)) {
    // v = radius_rate e_r + r dth e_t + climb e_z with e_r, e_t, e_z orthonormal.
    const double tau = t - o.t_ref_s;
    const double r = o.radius_m + o.radius_rate_mps * tau;
    const Eigen::Vector3d v_t = s.v_w - o.climb_mps * Eigen::Vector3d::UnitZ();
    const double tangential_sq = v_t.squaredNorm() - o.radius_rate_mps * o.radius_rate_mps;
    const double bound = std::fabs(r * o.rate_radps);
    if (tangential_sq > bound * bound * (1.0 + 1e-9) + 1e-9 * (1.0 + v_t.squaredNorm()))
      fuzz::fail(kTarget, "angular rate above rate_radps on a finite-turn orbit");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::Input in(data, size);
  const bool planar = in.flag();
  plan::VehiclePlan p;
  p.vehicle_id = in.raw<std::uint32_t>();
  p.contact_w = {in.real(), in.real(), in.real()};
  p.yaw_ref_rad = in.real();
  const std::size_t n = in.byte() % 7;
  for (std::size_t i = 0; i < n; ++i) {
    plan::Phase ph;
    ph.t_start_s = in.real();
    ph.t_tbg_end_s = in.real();
    ph.orbit = orbit(in, planar);
    p.phases.push_back(ph);
  }
  std::vector<double> times;
  for (int i = 0; i < 4; ++i) times.push_back(in.real());

  for (const double t : times) {
    const std::size_t k = p.active_phase(t);
    std::size_t expected = 0;
    for (std::size_t i = 0; i < p.phases.size(); ++i)
      if (p.phases[i].t_start_s <= t) expected = i;
    if (k != expected) fuzz::fail(kTarget, "active_phase is not the last phase started at t");
    for (const auto& ph : p.phases) check_sample(ph.orbit, t, planar);
    const control::Reference r = agent::Pilot::reference_at(p, t);
    if (!p.phases.empty() && r.phase != k) fuzz::fail(kTarget, "reference_at used another phase than active_phase");
  }
  (void)p.last_tbg_end_s();

  // The agent's step: the controller on the plan's reference, from a measured state of the input.
  agent::Pilot pilot(control::catch_gains(), p);
  core::VehicleState x;
  x.p_w = {in.real(), in.real(), in.real()};
  x.v_w = {in.real(), in.real(), in.real()};
  x.q_wb = Eigen::Quaterniond(in.real(), in.real(), in.real(), in.real());
  x.omega_b = {in.real(), in.real(), in.real()};
  const double dt = in.real();
  for (const double t : times) (void)pilot.update(t, dt, x);
  return 0;
}
