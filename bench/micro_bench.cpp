// Micro-benchmarks of the pure per-step code. Project target: one plant step
// plus one controller step <= 1 us per vehicle (1 ms steps, many vehicles per
// core in the in-process run).
//
//   kairos-bench-micro [--benchmark_filter=...] [--benchmark_repetitions=N]
#include <benchmark/benchmark.h>

#include <cstdint>

#include "kairos/core/state.hpp"
#include "kairos/dynamics/airframe.hpp"
#include "kairos/dynamics/sensor_noise.hpp"

// The controller is optional: built by another component, maybe not yet.
#if defined(KAIROS_BENCH_WITH_CONTROL) && __has_include("kairos/control/controller.hpp")
#include "kairos/control/controller.hpp"
#define KAIROS_BENCH_CONTROL 1
#else
#define KAIROS_BENCH_CONTROL 0
#endif

namespace {

using kairos::core::Command;
using kairos::core::VehicleState;
using kairos::dynamics::AirframeParams;
using kairos::dynamics::DisturbanceParams;
using kairos::dynamics::NoiseParams;
using kairos::dynamics::RigidBody;
using kairos::dynamics::SensorNoise;

constexpr double kDt = 1e-3;

VehicleState HoverState() {
  VehicleState s;
  s.p_w = Eigen::Vector3d(1.0, 1.0, 1.0);
  return s;
}

// An active disturbance so that the F_ext / r_cp path (sin, cross products)
// is part of the measured cost, as in the catch scenario.
DisturbanceParams Gust() {
  DisturbanceParams d;
  d.start_s = 0.0;
  d.force_w_n = Eigen::Vector3d(0.2, -0.1, 0.0);
  d.force_amplitude_w_n = Eigen::Vector3d(0.1, 0.1, 0.05);
  d.torque_b_nm = Eigen::Vector3d(1e-3, -1e-3, 0.0);
  d.frequency_hz = 0.5;
  return d;
}

// RigidBody::step (RK4, 4 derivative evaluations) under the hover command.
void BM_PlantStep(benchmark::State& st) {
  const AirframeParams params;
  RigidBody body(params, Gust(), HoverState());
  Command hover;
  hover.thrust_n = params.mass_kg * kairos::core::kGravity;
  std::uint64_t k = 0;
  for (auto _ : st) {
    body.step(hover, static_cast<double>(k) * kDt, kDt);
    ++k;
    benchmark::DoNotOptimize(body.state());
    benchmark::ClobberMemory();
  }
  if (!body.state().p_w.allFinite()) st.SkipWithError("plant state became non-finite");
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_PlantStep);

// SensorNoise::measure with every channel on (12 normal draws).
void BM_SensorNoise(benchmark::State& st) {
  NoiseParams p;
  p.position_m = 0.01;
  p.velocity_mps = 0.02;
  p.attitude_rad = 0.005;
  p.rate_radps = 0.01;
  SensorNoise noise(p, 42, 0);
  const VehicleState truth = HoverState();
  for (auto _ : st) {
    VehicleState m = noise.measure(truth);
    benchmark::DoNotOptimize(m);
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_SensorNoise);

#if KAIROS_BENCH_CONTROL
using kairos::control::Controller;
using kairos::control::Reference;

Reference HoverReference() {
  Reference ref;
  ref.p_w = Eigen::Vector3d(1.0, 1.0, 1.0);
  return ref;
}

// Controller::update on a state near the reference (closed loop with a
// copy of the plant so the inputs are realistic and keep changing).
void BM_ControllerStep(benchmark::State& st) {
  Controller ctrl(kairos::control::catch_gains());
  const Reference ref = HoverReference();
  VehicleState s = HoverState();
  s.p_w += Eigen::Vector3d(0.05, -0.03, 0.02);
  std::uint64_t k = 0;
  for (auto _ : st) {
    Command c = ctrl.update(static_cast<double>(k) * kDt, kDt, s, ref);
    benchmark::DoNotOptimize(c);
    // Keep the input moving slightly without a plant in the loop.
    s.p_w.x() += (k & 1u) ? 1e-6 : -1e-6;
    ++k;
  }
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_ControllerStep);

// The per-vehicle cost of one sim step: controller update + plant step in
// closed loop (target <= 1 us). Noise-free measurement.
void BM_PlantPlusController(benchmark::State& st) {
  const AirframeParams params;
  const VehicleState start = HoverState();
  RigidBody body(params, Gust(), start);
  Controller ctrl(kairos::control::catch_gains());
  const Reference ref = HoverReference();
  std::uint64_t k = 0;
  for (auto _ : st) {
    const double t = static_cast<double>(k) * kDt;
    const Command c = ctrl.update(t, kDt, body.state(), ref);
    body.step(c, t, kDt);
    ++k;
    benchmark::DoNotOptimize(body.state());
  }
  const auto& s = body.state();
  if (!s.p_w.allFinite() || !s.q_wb.coeffs().allFinite()) st.SkipWithError("closed loop became non-finite");
  st.counters["final_pos_err_m"] = (s.p_w - ref.p_w).norm();
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_PlantPlusController);
#endif

}  // namespace

BENCHMARK_MAIN();
