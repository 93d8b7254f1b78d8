// `kairos sweep`'s pure part (launch/sweep): the cases it samples, one case
// flown and judged, the command delay, and the sweep.json text.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "kairos/core/quaternion.hpp"
#include "kairos/sweep/command_delay.hpp"
#include "kairos/sweep/sweep.hpp"

namespace {
using namespace kairos;
constexpr double kRadToDeg = 57.295779513082320876798154814105;

const scenario::Scenario& catch_scenario() {
  static const scenario::Scenario s = scenario::load(KAIROS_SCENARIO_DIR "/catch.yaml");
  return s;
}

sweep::Options options(std::size_t cases, std::uint64_t seed = 1) {
  sweep::Options o;
  o.cases = cases;
  o.seed = seed;
  return o;
}

// Every field of a case, for equality checks.
nlohmann::json as_json(const sweep::Case& c) {
  const auto& ic = c.ic;
  return {c.index, c.kind, c.mass_scale, c.inertia_scale.x(), c.inertia_scale.y(), c.inertia_scale.z(), c.noise_seed,
          ic.position_w_m.x(), ic.position_w_m.y(), ic.position_w_m.z(), ic.velocity_w_mps.x(), ic.velocity_w_mps.y(),
          ic.velocity_w_mps.z(), ic.roll_deg, ic.pitch_deg, ic.yaw_deg, ic.rates_b_radps.x(), ic.rates_b_radps.y(),
          ic.rates_b_radps.z()};
}
}  // namespace

// Issue #12's ranges: within 3 m of the spawn centre (and 0.5 m outside it,
// above 0.2 m), tilt <= 15 deg, yaw <= 120 deg, rates <= 0.5 rad/s,
// velocities <= 0.5 m/s, mass and each principal moment in 1 +- spread.
TEST(SweepCases, EveryInitialConditionAndPlantIsInsideItsRange) {
  const auto& s = catch_scenario();
  sweep::Options o = options(400, 7);
  o.mass_spread = 0.3;
  o.inertia_spread = 0.2;
  const auto cases = sweep::sample_cases(s, o);
  ASSERT_EQ(cases.size(), 400u);
  const Eigen::Vector3d centre = sweep::spawn_centre(s);
  EXPECT_EQ(centre, s.catch_mission.target_w);
  double max_tilt = 0, max_yaw = 0, max_r = 0;
  for (const auto& c : cases) {
    const double r = (c.ic.position_w_m - centre).norm();
    EXPECT_LE(r, 3.0);
    EXPECT_GE(r, 0.5);
    EXPECT_GE(c.ic.position_w_m.z(), 0.2);
    EXPECT_LE(c.ic.velocity_w_mps.norm(), 0.5);
    EXPECT_LE(c.ic.rates_b_radps.norm(), 0.5);
    // The tilt of the attitude the vehicle starts in (its thrust axis to e_z).
    const Eigen::Vector3d b3 = core::quat_from_rpy(c.ic.roll_deg / kRadToDeg, c.ic.pitch_deg / kRadToDeg, 0.0) * Eigen::Vector3d::UnitZ();
    const double tilt = std::acos(std::min(1.0, b3.z())) * kRadToDeg;
    EXPECT_LE(tilt, 15.0 + 1e-9);
    EXPECT_LE(std::fabs(c.ic.yaw_deg), 120.0);
    EXPECT_GE(c.mass_scale, 0.7);
    EXPECT_LE(c.mass_scale, 1.3);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(c.inertia_scale[a], 0.8);
      EXPECT_LE(c.inertia_scale[a], 1.2);
    }
    max_tilt = std::max(max_tilt, tilt);
    max_yaw = std::max(max_yaw, std::fabs(c.ic.yaw_deg));
    max_r = std::max(max_r, r);
  }
  // ... and the ranges are really used (400 uniform draws reach their last 10 %).
  EXPECT_GT(max_tilt, 13.5);
  EXPECT_GT(max_yaw, 108.0);
  EXPECT_GT(max_r, 2.7);
}

// Mass and each principal moment are drawn independently: among the random
// cases, light vehicles with a heavy axis and axes scaled in opposite
// directions both occur.
TEST(SweepCases, MassAndEachInertiaAxisVaryIndependently) {
  const auto cases = sweep::sample_cases(catch_scenario(), options(200));
  int light_heavy_axis = 0, opposite_axes = 0;
  for (std::size_t i = 4; i < cases.size(); ++i) {
    const auto& c = cases[i];
    if (c.mass_scale < 0.9 && c.inertia_scale.maxCoeff() > 1.1) ++light_heavy_axis;
    if (c.inertia_scale.minCoeff() < 0.9 && c.inertia_scale.maxCoeff() > 1.1) ++opposite_axes;
  }
  EXPECT_GT(light_heavy_axis, 10);
  EXPECT_GT(opposite_axes, 40);
}

TEST(SweepCases, TheFourEnvelopeCornersComeFirstForAnySpread) {
  for (double spread : {0.3, 0.15}) {
    sweep::Options o = options(10);
    o.mass_spread = spread;
    o.inertia_spread = 2 * spread;
    const auto cases = sweep::sample_cases(catch_scenario(), o);
    const double ml = 1 - spread, mh = 1 + spread, jl = 1 - 2 * spread, jh = 1 + 2 * spread;
    const double want[4][2] = {{ml, jh}, {mh, jl}, {ml, jl}, {mh, jh}};
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(cases[i].mass_scale, want[i][0]) << i;
      EXPECT_EQ(cases[i].inertia_scale, Eigen::Vector3d::Constant(want[i][1])) << i;
      EXPECT_EQ(cases[i].kind.rfind("corner:", 0), 0u) << cases[i].kind;
    }
    EXPECT_EQ(cases[0].kind, "corner: mass low x inertia high");
    EXPECT_EQ(cases[1].kind, "corner: mass high x inertia low");
    for (std::size_t i = 4; i < cases.size(); ++i) EXPECT_EQ(cases[i].kind, "random");
  }
}

TEST(SweepCases, TheSameSeedGivesTheSameCasesAndAnotherSeedOthers) {
  const auto a = sweep::sample_cases(catch_scenario(), options(30, 5));
  const auto b = sweep::sample_cases(catch_scenario(), options(30, 5));
  const auto c = sweep::sample_cases(catch_scenario(), options(30, 6));
  std::set<std::uint64_t> noise_seeds;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(as_json(a[i]), as_json(b[i])) << i;
    EXPECT_NE(as_json(a[i]), as_json(c[i])) << i;
    noise_seeds.insert(a[i].noise_seed);
  }
  EXPECT_EQ(noise_seeds.size(), a.size());  // every case its own sensor noise
  // A longer sweep starts with the same cases: --cases only appends.
  const auto longer = sweep::sample_cases(catch_scenario(), options(60, 5));
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(as_json(a[i]), as_json(longer[i])) << i;
}

// The JSON of a sweep does not depend on how its cases were scheduled: run in
// order on one thread, or backwards and split over two threads (what --jobs
// does), the text is the same byte for byte.
TEST(SweepCases, SweepJsonIsTheSameBytesWhateverTheScheduling) {
  const auto& s = catch_scenario();
  const sweep::Options o = options(6, 3);
  const auto cases = sweep::sample_cases(s, o);
  std::vector<sweep::CaseResult> serial(cases.size()), threaded(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) serial[i] = sweep::run_case(s, cases[i], o);
  std::thread t1([&] {
    for (std::size_t i = cases.size(); i-- > 0;)
      if (i % 2 == 0) threaded[i] = sweep::run_case(s, cases[i], o);
  });
  std::thread t2([&] {
    for (std::size_t i = cases.size(); i-- > 0;)
      if (i % 2 == 1) threaded[i] = sweep::run_case(s, cases[i], o);
  });
  t1.join();
  t2.join();
  EXPECT_EQ(sweep::to_json(s, o, cases, serial), sweep::to_json(s, o, cases, threaded));
}

TEST(SweepInertia, EachPrincipalMomentIsScaledAndTheAxesKept) {
  const Eigen::Matrix3d j = catch_scenario().airframe.inertia_kgm2;
  EXPECT_EQ(sweep::scale_principal_inertia(j, Eigen::Vector3d::Ones()), j);  // bit for bit
  const Eigen::Vector3d scale(0.7, 1.3, 0.9);
  const Eigen::Matrix3d js = sweep::scale_principal_inertia(j, scale);
  EXPECT_EQ(js, js.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> a(j), b(js);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d axis = a.eigenvectors().col(k);
    EXPECT_NEAR(axis.dot(js * axis), scale[k] * a.eigenvalues()[k], 1e-15) << k;  // Rayleigh quotient on the old axis
    EXPECT_NEAR((js * axis - scale[k] * a.eigenvalues()[k] * axis).norm(), 0.0, 1e-15) << k;  // still an axis
  }
  EXPECT_GT(b.eigenvalues().minCoeff(), 0.0);
}

TEST(SweepCommandDelay, ZeroStepsHandsTheCommandsThroughAndDStepsShiftsThemByD) {
  std::vector<core::Command> c(2);
  sweep::CommandDelay none(2, 0);
  EXPECT_EQ(&none.apply(c), &c);
  sweep::CommandDelay d3(2, 3);
  for (int k = 0; k < 10; ++k) {
    c[0].thrust_n = k + 1.0;
    c[1].torque_b = Eigen::Vector3d::Constant(-(k + 1.0));
    const auto& out = d3.apply(c);
    ASSERT_EQ(out.size(), 2u);
    if (k < 3) {  // nothing computed 3 steps ago yet: motors idle
      EXPECT_EQ(out[0].thrust_n, 0.0) << k;
      EXPECT_EQ(out[1].torque_b, Eigen::Vector3d::Zero()) << k;
    } else {      // the command of step k - 3
      EXPECT_EQ(out[0].thrust_n, k - 3 + 1.0) << k;
      EXPECT_EQ(out[1].torque_b, Eigen::Vector3d::Constant(-(k - 3 + 1.0))) << k;
    }
  }
}

// One corner case flown through the whole catch: judged a pass with the
// scenario's criteria and figures inside what a pass means.
TEST(SweepRunCase, ACornerCaseArrivesAndIsJudgedAPass) {
  const auto& s = catch_scenario();
  const sweep::Options o = options(4, 1);
  const auto cases = sweep::sample_cases(s, o);
  const sweep::CaseResult r = sweep::run_case(s, cases[0], o);  // mass low x inertia high
  EXPECT_FALSE(r.diverged) << r.why;
  EXPECT_TRUE(r.criteria_met) << r.criteria_failure;
  EXPECT_LE(r.e_tb_m, s.success.arrival_error_max_m);
  EXPECT_LE(r.rms_after_tb_m, s.success.rms_after_tb_max_m);
  EXPECT_GT(r.peak_thrust_n, 0.7 * s.airframe.mass_kg * 9.81);  // it held its weight
  EXPECT_LE(r.peak_thrust_n, s.controller.smc.position.u_max_n);
  EXPECT_LE(r.peak_torque_nm, s.controller.smc.attitude.torque_max_nm.maxCoeff());
}

// The judge can say no: gains 20x too soft in attitude lose the vehicle (the
// premise of test_control_envelope's diverging case) and the case says why.
TEST(SweepRunCase, ADivergingControllerIsJudgedDivergedWithItsReason) {
  scenario::Scenario s = catch_scenario();
  s.controller.smc.attitude.kd.setConstant(0.04);
  s.controller.smc.position.kd.setConstant(60.0);
  const sweep::Options o = options(4, 1);
  const auto cases = sweep::sample_cases(s, o);
  const sweep::CaseResult r = sweep::run_case(s, cases[0], o);
  EXPECT_TRUE(r.diverged);
  EXPECT_FALSE(r.why.empty());
  EXPECT_FALSE(r.criteria_met);
  EXPECT_GE(r.diverged_at_s, 0.0);
  EXPECT_LT(r.diverged_at_s, s.duration_s);
  const sweep::Summary sum = sweep::summarize({r});
  EXPECT_EQ(sum.diverged, 1u);
  EXPECT_FALSE(sum.passed());
  EXPECT_TRUE(std::isnan(sum.worst_e_tb_m));  // worst figures are over the cases that held
}

// A command delay reaches the plant: the same case flies differently with
// 5 steps of delay than with none.
TEST(SweepRunCase, TheDelayStepsChangeTheFlight) {
  const auto& s = catch_scenario();
  sweep::Options o = options(4, 1);
  const auto cases = sweep::sample_cases(s, o);
  const sweep::CaseResult r0 = sweep::run_case(s, cases[1], o);
  o.delay_steps = 5;
  const sweep::CaseResult r5 = sweep::run_case(s, cases[1], o);
  EXPECT_NE(r0.e_tb_m, r5.e_tb_m);
  EXPECT_NE(r0.rms_after_tb_m, r5.rms_after_tb_m);
}

TEST(SweepOptions, BadOptionsAndUnknownControllersAreOneLineErrorsNamingTheFix) {
  EXPECT_EQ(sweep::check(options(4)), "");
  EXPECT_NE(sweep::check(options(3)).find("--cases 4"), std::string::npos);
  sweep::Options o = options(10);
  o.mass_spread = 1.0;
  EXPECT_NE(sweep::check(o).find("--mass-spread"), std::string::npos);
  o.mass_spread = 0.3;
  o.inertia_spread = -0.1;
  EXPECT_NE(sweep::check(o).find("--inertia-spread"), std::string::npos);
  scenario::Scenario s = catch_scenario();
  EXPECT_EQ(sweep::select_controller(s, "lee"), "");
  EXPECT_EQ(s.controller.type, control::ControllerType::kLee);
  EXPECT_EQ(sweep::select_controller(s, ""), "");  // empty: the scenario's type stays
  EXPECT_EQ(s.controller.type, control::ControllerType::kLee);
  EXPECT_EQ(sweep::select_controller(s, "smc_tbg"), "");
  EXPECT_EQ(s.controller.type, control::ControllerType::kSmcTbg);
  const std::string e = sweep::select_controller(s, "pid");
  EXPECT_NE(e.find("'pid'"), std::string::npos);
  EXPECT_NE(e.find("smc_tbg"), std::string::npos);
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(SweepJson, TheDocumentCarriesEveryCaseTheDefinitionsAndTheSummary) {
  const auto& s = catch_scenario();
  const sweep::Options o = options(4, 2);
  const auto cases = sweep::sample_cases(s, o);
  std::vector<sweep::CaseResult> results(cases.size());
  results[0].e_tb_m = 1e-3;
  results[0].rms_after_tb_m = 2e-4;
  results[0].criteria_met = true;
  results[1].e_tb_m = 3e-3;
  results[1].rms_after_tb_m = 1e-4;
  results[1].criteria_met = true;
  results[2].diverged = true;
  results[2].why = "spin";
  results[3].e_tb_m = 2e-3;
  results[3].rms_after_tb_m = 5e-4;
  results[3].criteria_failure = "vehicle 0: RMS";
  const auto j = nlohmann::json::parse(sweep::to_json(s, o, cases, results));
  ASSERT_EQ(j["cases"].size(), 4u);
  EXPECT_EQ(j["controller"], "smc_tbg");
  EXPECT_EQ(j["definitions"]["diverged"], sweep::diverged_definition());
  EXPECT_TRUE(j["cases"][2]["diverged"].get<bool>());
  EXPECT_TRUE(j["cases"][2]["e_tb_m"].is_null());
  EXPECT_EQ(j["cases"][1]["mass_scale"], 1.3);
  const auto& sum = j["summary"];
  EXPECT_EQ(sum["diverged"], 1);
  EXPECT_EQ(sum["criteria_failed"], 2);
  EXPECT_FALSE(sum["passed"].get<bool>());
  EXPECT_EQ(sum["worst_e_tb_m"], 3e-3);
  EXPECT_EQ(sum["worst_e_tb_case"], 1);
  EXPECT_EQ(sum["worst_rms_after_tb_m"], 5e-4);
  EXPECT_EQ(sum["worst_rms_case"], 3);
}
