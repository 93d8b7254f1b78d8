// `kairos sweep`: Monte Carlo robustness of a scenario's controller over
// initial conditions and the airframe envelope, in process. Pure (no threads,
// clocks or I/O): the shell (launch/src/sweep_cmd.cpp) runs the cases on a
// thread pool and writes what to_json returns.
//
// A case is ONE vehicle flying the scenario's mission (its plan, disturbance,
// sensor noise, duration) from a random initial condition on a scaled plant;
// cases are independent, so one vehicle per case isolates the controller from
// the multi-vehicle assignment and lets every case have its own plant.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "kairos/scenario/scenario.hpp"

namespace kairos::sweep {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The sampling ranges of the initial conditions (issue #12). Tilt, yaw and
/// rate bounds are the scenario's spawn section's (defaults 15 deg, 120 deg,
/// 0.5 rad/s).
inline constexpr double kPositionRadiusM = 3.0;      ///< around the spawn centre
inline constexpr double kPositionMinRadiusM = 0.5;   ///< not already at the contact point
inline constexpr double kMinAltitudeM = 0.2;         ///< starts above the ground plane z = 0
inline constexpr double kVelocityMaxMps = 0.5;

/// What "diverged" means (see judge in sweep.cpp); written into sweep.json.
inline constexpr double kSpinRadps = 30.0;              ///< |omega| above this: a spin
inline constexpr double kWindowGrowth = 1.5;            ///< in a TBG window: error > 1.5 e0 + 0.2 m
inline constexpr double kWindowSlackM = 0.2;
inline constexpr double kAfterWindowsErrorM = 0.1;      ///< after the last window: error > 0.1 m
inline constexpr double kSaturatedMaxS = 0.5;           ///< at the safety envelope longer than this
std::string diverged_definition();

struct Options {
  std::string controller;  ///< smc_tbg | lee; empty: the scenario's controller.type
  std::size_t cases = 100;
  std::uint64_t seed = 1;
  double mass_spread = 0.3;     ///< mass scaled in [1 - spread, 1 + spread]
  double inertia_spread = 0.3;  ///< each principal moment, independently
  std::uint64_t delay_steps = 0;
};

/// "" or the one-line error (bad spreads, too few cases).
std::string check(const Options& o);

/// Sets the scenario's controller.type to NAME (empty: keep the scenario's):
/// "" or the one-line error.
std::string select_controller(scenario::Scenario& s, const std::string& name);

struct Case {
  std::size_t index = 0;
  std::string kind;                 ///< "corner: mass low x inertia high", ..., or "random"
  scenario::InitialCondition ic;
  double mass_scale = 1.0;
  Eigen::Vector3d inertia_scale = Eigen::Vector3d::Ones();  ///< principal moments, ascending
  std::uint64_t noise_seed = 0;     ///< the world's seed (sensor noise) for this case
};

/// The four envelope corners first (mass low x inertia high, mass high x
/// inertia low, all low, all high), then random cases; every initial
/// condition random. Depends only on (s, o): the same list for any --jobs.
std::vector<Case> sample_cases(const scenario::Scenario& s, const Options& o);

/// Centre of the initial positions: the catch target, or the first listed
/// start of a track mission (where the scenario's spawn is centred).
Eigen::Vector3d spawn_centre(const scenario::Scenario& s);

/// J' = R diag(scale) diag(lambda) R^T for J = R diag(lambda) R^T (lambda
/// ascending): each principal moment scaled, the principal axes kept; a
/// scale of ones returns J exactly.
Eigen::Matrix3d scale_principal_inertia(const Eigen::Matrix3d& j, const Eigen::Vector3d& scale);

struct CaseResult {
  double e_tb_m = kNaN;                 ///< |p(t_b) - contact| (true state); NaN if t_b was not reached
  double rms_after_tb_m = kNaN;         ///< RMS error after the last TBG window; NaN if not flown to the end
  double max_error_after_tb_m = kNaN;   ///< largest error to the reference after t_b
  double peak_thrust_n = 0.0;           ///< largest commanded thrust
  double peak_torque_nm = 0.0;          ///< largest commanded |tau_i| over the three axes
  double saturated_s = 0.0;             ///< time the command spent at the safety envelope
  double max_rate_radps = 0.0;          ///< largest |omega|
  bool diverged = false;
  std::string why;                      ///< why it diverged (the first rule broken)
  double diverged_at_s = kNaN;
  bool criteria_met = false;            ///< the scenario's success criteria (and not diverged)
  std::string criteria_failure;
};

/// Flies one case to the end of the scenario (or until it diverges) and judges it.
CaseResult run_case(const scenario::Scenario& s, const Case& c, const Options& o);

struct Summary {
  std::size_t cases = 0, diverged = 0, criteria_failed = 0;
  double worst_e_tb_m = kNaN;     ///< over the cases that did not diverge
  std::size_t worst_e_tb_case = 0;
  double worst_rms_after_tb_m = kNaN;
  std::size_t worst_rms_case = 0;
  bool passed() const { return diverged == 0 && criteria_failed == 0; }
};
Summary summarize(const std::vector<CaseResult>& results);

/// sweep.json: the options, the definitions, every case and the summary.
/// Deterministic text (no wall time): the same bytes for any number of jobs.
std::string to_json(const scenario::Scenario& s, const Options& o, const std::vector<Case>& cases,
                    const std::vector<CaseResult>& results);

}  // namespace kairos::sweep
