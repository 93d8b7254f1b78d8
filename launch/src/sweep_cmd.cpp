#include "sweep_cmd.hpp"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "inprocess.hpp"
#include "kairos/node/common.hpp"
#include "kairos/node/exit_codes.hpp"

namespace kairos::launch {

namespace {

void progress(bool tty, std::size_t done, std::size_t n, std::size_t diverged, double wall_s) {
  if (tty) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(kWidth * done / n);
    std::fprintf(stderr, "\rkairos sweep: [%.*s%.*s] %zu/%zu cases, %zu diverged, %.0f s ", filled,
                 "##############################", kWidth - filled, "..............................", done, n, diverged,
                 wall_s);
  } else {
    std::fprintf(stderr, "kairos sweep: %zu/%zu cases, %zu diverged, %.0f s\n", done, n, diverged, wall_s);
  }
}

}  // namespace

int run_sweep(SweepCli& c, const std::atomic<bool>& stop) {
  scenario::Scenario s = scenario::load(c.scenario_path);
  for (const std::string& err : {sweep::select_controller(s, c.opt.controller), sweep::check(c.opt)})
    if (!err.empty()) {
      std::fprintf(stderr, "kairos: %s\n", err.c_str());
      return node::kExitUsage;
    }
  c.opt.controller = control::to_string(s.controller.type);  // what every case flies, named in sweep.json
  if (c.out_dir.empty()) c.out_dir = "runs/sweep-" + s.name;
  if (!node::make_dirs(c.out_dir)) {
    std::fprintf(stderr, "kairos: cannot create sweep directory '%s': %s (choose another with --out)\n", c.out_dir.c_str(),
                 std::strerror(errno));
    return node::kExitUsage;
  }
  const std::vector<sweep::Case> cases = sweep::sample_cases(s, c.opt);
  const std::size_t n = cases.size();
  std::size_t jobs = c.jobs ? c.jobs : std::max(1u, std::thread::hardware_concurrency());
  jobs = std::min(jobs, n);

  // Each worker takes the next case index; a case writes only its own slot.
  std::vector<sweep::CaseResult> results(n);
  std::atomic<std::size_t> next{0}, done{0}, diverged{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::string error;
  auto worker = [&] {
    while (!stop.load(std::memory_order_relaxed) && !failed.load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n) break;
      try {
        results[i] = sweep::run_case(s, cases[i], c.opt);
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty()) error = "case " + std::to_string(i) + ": " + e.what();
        failed.store(true);
      }
      if (results[i].diverged) diverged.fetch_add(1);
      done.fetch_add(1);
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  std::vector<std::thread> pool;
  for (std::size_t j = 0; j < jobs; ++j) pool.emplace_back(worker);
  const bool tty = isatty(fileno(stderr));
  std::size_t shown = SIZE_MAX;
  // Workers end after their current case once every case is taken or on
  // stop; a case is bounded by the scenario's duration.
  for (;;) {
    const std::size_t d = done.load();
    // TTY: every change; otherwise a line per 10 % of the cases.
    if (d != shown && (tty || shown == SIZE_MAX || d == n || d * 10 / n != shown * 10 / n)) {
      progress(tty, d, n, diverged.load(), wall());
      shown = d;
    }
    if (d == n || stop.load() || failed.load()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (std::thread& t : pool) t.join();
  const double wall_s = wall();
  if (tty) std::fprintf(stderr, "\n");
  if (!error.empty()) {
    std::fprintf(stderr, "kairos: sweep stopped: %s\n", error.c_str());
    return node::kExitMiddleware;
  }
  if (stop.load() && done.load() < n) {
    std::fprintf(stderr, "kairos: sweep interrupted after %zu of %zu cases; sweep.json not written\n", done.load(), n);
    return node::kExitInterrupted;
  }

  const std::string json_path = c.out_dir + "/sweep.json";
  std::FILE* f = std::fopen(json_path.c_str(), "wb");
  const std::string text = sweep::to_json(s, c.opt, cases, results);
  if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "kairos: cannot write %s: %s\n", json_path.c_str(), std::strerror(errno));
    return node::kExitMiddleware;
  }
  if (!c.no_plot) run_plot_script("plot_sweep.py", {json_path, c.out_dir + "/sweep.png"}, "sweep.png");

  const sweep::Summary sum = sweep::summarize(results);
  for (std::size_t i = 0; i < n; ++i) {
    const sweep::Case& k = cases[i];
    const sweep::CaseResult& r = results[i];
    if (r.criteria_met) continue;
    char verdict[256];
    if (r.diverged)
      std::snprintf(verdict, sizeof verdict, "DIVERGED at %.3f s: %s", r.diverged_at_s, r.why.c_str());
    else
      std::snprintf(verdict, sizeof verdict, "%s", r.criteria_failure.c_str());
    std::printf("case %zu (%s): mass x%.3f, inertia x(%.3f %.3f %.3f), start %.2f m from the centre, yaw %.0f deg: %s\n",
                i, k.kind.c_str(), k.mass_scale, k.inertia_scale.x(), k.inertia_scale.y(), k.inertia_scale.z(),
                (k.ic.position_w_m - sweep::spawn_centre(s)).norm(), k.ic.yaw_deg, verdict);
  }
  char worst[160] = "no case held to judge worst figures over";
  if (!std::isnan(sum.worst_e_tb_m))
    std::snprintf(worst, sizeof worst, "worst e(t_b) %.3f mm (case %zu), worst RMS after t_b %.3f mm (case %zu)",
                  1e3 * sum.worst_e_tb_m, sum.worst_e_tb_case, 1e3 * sum.worst_rms_after_tb_m, sum.worst_rms_case);
  std::printf("%s: %zu cases (%s), %zu diverged, %zu failed the scenario's criteria; %s; %.1f s on %zu threads; %s\n",
              s.name.c_str(), n, c.opt.controller.c_str(), sum.diverged, sum.criteria_failed, worst, wall_s, jobs,
              json_path.c_str());
  return sum.passed() ? node::kExitOk : node::kExitCriteria;
}

}  // namespace kairos::launch
