// kairos-bench network: the latency-tolerance study of the prescribed-time
// catch (see network.cpp).
#pragma once

#include <atomic>
#include <string>

namespace kairos::bench {

struct NetworkOptions {
  std::string dds = "cyclone,fastdds";     ///< vendor specs: cyclone | fastdds | mixed
  std::string delays_ms = "0,1,2,5,10,20,50";  ///< one-way delay on the sim's link [ms]
  std::string loss_pct = "0,1,5";          ///< loss in each direction of the sim's link [%]
  int refine = 2;                          ///< bisection points between the last delay within tolerance and the next
  double tolerance_m = 0.01;               ///< e(t_b) bound the tolerated delay is defined by [m]
  std::string scenario;                    ///< default scenarios/catch.yaml
  std::string out;                         ///< default bench-out/network
  double point_timeout_s = 0.0;            ///< 0: scenario duration + 90 s
  unsigned seed = 1;                       ///< relay loss seed base (each point derives its own)
  double jitter_ms = 0.0;                  ///< uniform +- jitter around the delay, each direction [ms]
  std::string controller;  ///< --controller for every `kairos run` (smc_tbg | lee); empty: the scenario's controller.type
  /// Playout delay of each point: "auto" (playout_steps_for: the loop delay
  /// 2 (d + jitter) plus kPlayoutMarginMs, in steps), "none" (the sim holds
  /// the newest command), or a number of steps.
  std::string playout = "auto";
};

/// Compute, DDS and scheduling time on top of the wire's loop delay that the
/// automatic playout leaves each command [ms] (a loaded 2-core host's p99
/// command round trip without impairment is ~1-2 ms).
inline constexpr double kPlayoutMarginMs = 3.0;
/// The automatic playout delay for a one-way delay and jitter, in steps of dt_s.
int playout_steps_for(double delay_ms, double jitter_ms, double dt_s);

// Exit codes: 0 every point ran, 1 a point's harness failed (the others are
// still written), 2 cannot run (binaries/harness missing), 3 usage, 4 skipped:
// no root / network namespaces (one line says why), 130 interrupted.
int cmd_network(const NetworkOptions& o, const std::atomic<bool>& stop);

}  // namespace kairos::bench
