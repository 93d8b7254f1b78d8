// kairos-bench network: how much network delay and loss the prescribed-time
// catch tolerates.
//
// Every point is one real-time catch (1 kHz wall clock, the sim applying the
// newest command it holds) over four network namespaces -- sim | planner |
// agent 0 | agent 1 -- with the sim's link through kairos-netem: a one-way
// delay d and a loss p in each direction, so each state reaches the agents d
// late and each command reaches the sim d late (loop delay 2 d on top of the
// one-step compute budget). The namespaces, relay and processes are those of
// the distributed test harness (tests/distributed/run.sh, case `netpoint`),
// which removes all of them after every point.
//
// For each vendor spec and loss level, the grid of delays is run in order;
// then `refine` bisection points between the largest grid delay whose e(t_b)
// stays within the tolerance and the next one locate the tolerated delay more
// finely. Writes OUT/network.json, OUT/network.png and keeps every run
// directory under OUT/points/.
#include "network.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "kairos/scenario/scenario.hpp"
#include "proc.hpp"

#ifndef KAIROS_SOURCE_DIR
#define KAIROS_SOURCE_DIR "."
#endif

namespace kairos::bench {
namespace {

using nlohmann::json;

std::vector<double> parse_numbers(const std::string& s, const char* what) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0' || !std::isfinite(x) || x < 0)
      throw std::invalid_argument(std::string(what) + " '" + s + "' is not a list of non-negative numbers like 0,1,2");
    v.push_back(x);
  }
  if (v.empty()) throw std::invalid_argument(std::string(what) + " is empty");
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

std::vector<std::string> parse_specs(const std::string& s) {
  std::vector<std::string> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    if (item != "cyclone" && item != "fastdds" && item != "mixed")
      throw std::invalid_argument("--dds: unknown vendor spec '" + item + "' (cyclone, fastdds or mixed)");
    v.push_back(item);
  }
  if (v.empty()) throw std::invalid_argument("--dds is empty");
  return v;
}

std::string fmt(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

// `key=value` (integer) in a relay exit line, -1 when absent.
long field(const std::string& line, const std::string& key) {
  const auto p = line.find(key + "=");
  if (p == std::string::npos) return -1;
  return std::atol(line.c_str() + p + key.size() + 1);
}

struct Point {
  json j;
  bool harness_ok = false;
  double e_max = INFINITY;  // max over vehicles of e(t_b); inf when diverged or not finite
};

Point run_point(const NetworkOptions& o, const std::string& bin, const std::string& spec, double delay_ms,
                double loss_pct, int playout_steps, const std::string& dir, double timeout_s,
                const std::atomic<bool>& stop, bool& skipped, std::string& skip_reason) {
  Point pt;
  make_dirs(dir);
  const std::string harness = std::string(KAIROS_SOURCE_DIR) + "/tests/distributed/run.sh";
  // Relay seed per point: reproducible, and different loss patterns per point.
  const unsigned seed = o.seed * 1000003u + static_cast<unsigned>(std::lround(delay_ms * 100)) * 131u +
                        static_cast<unsigned>(std::lround(loss_pct * 100));
  const std::string log = dir + "/netpoint.log";
  std::vector<std::string> args{"/bin/bash", harness, "--bin", bin, "--src", KAIROS_SOURCE_DIR, "netpoint", spec,
                                fmt(delay_ms), fmt(loss_pct), std::to_string(seed), o.scenario, fmt(o.jitter_ms)};
  if (playout_steps > 0) args.insert(args.end(), {"--playout-steps", std::to_string(playout_steps)});
  if (!o.controller.empty()) args.insert(args.end(), {"--controller", o.controller});
  Child c(args, log, {"KN_WORK=" + dir});
  int rc = -1;
  const double t_end = mono_s() + timeout_s;
  while (mono_s() < t_end && !stop.load()) {
    rc = c.wait_for(std::chrono::milliseconds(200));
    if (rc >= 0) break;
  }
  // The harness cleans its namespaces on SIGTERM: give it time before SIGKILL.
  if (rc < 0) c.stop(std::chrono::milliseconds(15000));
  pt.j = json{{"dds", spec},           {"delay_ms", delay_ms},
              {"jitter_ms", o.jitter_ms}, {"loss_pct", loss_pct},
              {"controller", o.controller.empty() ? "scenario" : o.controller}, {"playout_steps", playout_steps},
              {"relay_seed", seed},     {"log", log}};
  const std::string text = slurp(log);
  if (rc == 77) {
    skipped = true;
    const auto p = text.find("SKIP: ");
    skip_reason = p == std::string::npos ? "the namespace harness skipped" : text.substr(p + 6, text.find('\n', p) - p - 6);
    return pt;
  }
  std::string run_dir;
  {
    const auto p = text.rfind("netpoint: run_dir=");
    if (p != std::string::npos) run_dir = text.substr(p + 18, text.find('\n', p) - p - 18);
  }
  std::ifstream mf(run_dir + "/metrics.json");
  const json m = run_dir.empty() ? json() : json::parse(mf, nullptr, false);
  if (rc != 0 || !m.is_object()) {
    pt.j["error"] = rc < 0 ? "point exceeded " + fmt(timeout_s) + " s (stopped)"
                           : "harness exited " + std::to_string(rc) + ":\n" + tail_of(log, 8);
    return pt;
  }
  pt.harness_ok = true;
  pt.j["run_dir"] = run_dir;
  json errs = json::array(), rms_after = json::array();
  double e_max = 0, rms_after_max = 0;
  bool diverged = false;
  long late = 0, missing = 0;
  for (const json& v : m.value("vehicles", json::array())) {
    const bool div = v.value("diverged", false) || !v["arrival_error_m"].is_number();
    diverged = diverged || div;
    errs.push_back(v["arrival_error_m"]);
    rms_after.push_back(v["rms_error_after_tb_m"]);
    if (div) {
      e_max = INFINITY;
    } else {
      e_max = std::max(e_max, v["arrival_error_m"].get<double>());
    }
    auto num = [](const json& x) { return x.is_number() ? x.get<double>() : INFINITY; };
    rms_after_max = std::max(rms_after_max, div ? INFINITY : num(v["rms_error_after_tb_m"]));
    late += v.value("late_commands", 0L);
    missing += v.value("missing_commands", 0L);
  }
  auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  pt.e_max = e_max;
  pt.j["arrival_error_m"] = errs;
  pt.j["arrival_error_max_m"] = finite_or_null(e_max);
  pt.j["rms_error_after_tb_m"] = rms_after;
  pt.j["rms_error_after_tb_max_m"] = finite_or_null(rms_after_max);
  pt.j["diverged"] = diverged;
  pt.j["within_tolerance"] = e_max <= o.tolerance_m;
  pt.j["run_success"] = m.value("success", false);
  pt.j["failure"] = m.value("failure", std::string());
  const double steps = static_cast<double>(m.value("steps", 0)) * static_cast<double>(std::max<std::size_t>(1, errs.size()));
  pt.j["late_fraction"] = steps > 0 ? json(static_cast<double>(late) / steps) : json(nullptr);
  pt.j["missing_commands"] = missing;
  pt.j["p99_age_steps"] = m.value("command_age_p99_steps", json());
  pt.j["command_rtt_p50_us"] = m.value("command_rtt_p50_us", json());
  pt.j["command_rtt_p99_us"] = m.value("command_rtt_p99_us", json());
  pt.j["realtime_slip_s"] = m.value("realtime_slip_s", json());
  pt.j["wall_s"] = m.value("wall_s", json());
  // What the relay really dropped (a->b: the sim's states out, b->a: commands in).
  std::istringstream ls(text);
  std::string line;
  while (std::getline(ls, line)) {
    for (const char* dirn : {"a->b", "b->a"}) {
      if (line.find(std::string("exit ") + dirn) == std::string::npos) continue;
      const long rx = field(line, "received"), lost = field(line, "(loss");
      if (rx > 0 && lost >= 0)
        pt.j[std::string(dirn) == "a->b" ? "measured_loss_pct_from_sim" : "measured_loss_pct_to_sim"] =
            100.0 * static_cast<double>(lost) / static_cast<double>(rx);
    }
  }
  return pt;
}

// Largest delay d such that every measured delay <= d is within tolerance
// (a prefix: a lucky pass above a failure does not count); null when even the
// smallest fails.
json tolerated(std::map<double, double> e_by_delay, double tol) {
  json best = nullptr;
  for (const auto& [d, e] : e_by_delay) {
    if (!(e <= tol)) break;
    best = d;
  }
  return best;
}

}  // namespace

int playout_steps_for(double delay_ms, double jitter_ms, double dt_s) {
  return static_cast<int>(std::ceil((2.0 * (delay_ms + jitter_ms) + kPlayoutMarginMs) * 1e-3 / dt_s));
}

int cmd_network(const NetworkOptions& o_in, const std::atomic<bool>& stop) {
  NetworkOptions o = o_in;
  std::vector<std::string> specs;
  std::vector<double> delays, losses;
  try {
    specs = parse_specs(o.dds);
    delays = parse_numbers(o.delays_ms, "--delays-ms");
    losses = parse_numbers(o.loss_pct, "--loss-pct");
    for (double l : losses)
      if (l > 100) throw std::invalid_argument("--loss-pct: " + fmt(l) + " is above 100");
    if (!std::isfinite(o.jitter_ms) || o.jitter_ms < 0)
      throw std::invalid_argument("--jitter-ms: " + fmt(o.jitter_ms) + " is not a non-negative number of ms");
    if (!o.controller.empty() && o.controller != "smc_tbg" && o.controller != "lee")
      throw std::invalid_argument("--controller: '" + o.controller + "' is not a controller (smc_tbg or lee)");
    if (o.playout != "auto" && o.playout != "none") {
      char* end = nullptr;
      const long n = std::strtol(o.playout.c_str(), &end, 10);
      if (o.playout.empty() || *end != '\0' || n < 0 || n > 10000)
        throw std::invalid_argument("--playout: '" + o.playout + "' is not auto, none or a number of steps 0..10000");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-bench network: %s\n", e.what());
    return 3;
  }
  if (o.scenario.empty()) o.scenario = std::string(KAIROS_SOURCE_DIR) + "/scenarios/catch.yaml";
  o.scenario = absolute(o.scenario);
  scenario::Scenario sc;
  try {
    sc = scenario::load(o.scenario);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-bench network: %s\n", e.what());
    return 3;
  }
  const std::string bin = self_dir();
  for (const char* b : {"kairos", "kairos-sim", "kairos-planner", "kairos-agent", "kairos-netem"})
    if (!executable(bin + "/" + b)) {
      std::fprintf(stderr, "kairos-bench network: %s/%s is not built (build the whole project: ./kairos test builds it)\n",
                   bin.c_str(), b);
      return 2;
    }
  if (!file_exists(std::string(KAIROS_SOURCE_DIR) + "/tests/distributed/run.sh")) {
    std::fprintf(stderr, "kairos-bench network: the namespace harness %s/tests/distributed/run.sh is missing\n",
                 KAIROS_SOURCE_DIR);
    return 2;
  }
  if (o.out.empty()) o.out = "bench-out/network";
  o.out = absolute(o.out);
  if (!make_dirs(o.out + "/points")) {
    std::fprintf(stderr, "kairos-bench network: cannot create %s\n", o.out.c_str());
    return 3;
  }
  const double timeout_s = o.point_timeout_s > 0 ? o.point_timeout_s : sc.duration_s + 90.0;
  const std::size_t planned = specs.size() * losses.size() * (delays.size() + static_cast<std::size_t>(o.refine));
  json points = json::array();
  json tol = json::object();
  const double t_start = mono_s();
  std::size_t done = 0;
  int rc = 0;
  auto write = [&] {
    json doc{{"scenario", o.scenario},
             {"t_b_s", sc.t_b_s()},
             {"duration_s", sc.duration_s},
             {"mode", "realtime"},
             {"jitter_ms", o.jitter_ms},
             {"controller", o.controller.empty() ? "scenario" : o.controller},
             {"playout", o.playout},
             {"topology", "sim | planner | agent 0 | agent 1 in 4 network namespaces on one bridge; the sim's link "
                          "through kairos-netem (delay_ms one-way and loss_pct in each direction)"},
             {"tolerance_m", o.tolerance_m},
             {"rms_note", "rms_error_after_tb_m: RMS distance to the reference on the circle after t_b, once the "
                          "second TBG window (the capture onto the circle) has ended, as in metrics.json"},
             {"tolerated_delay_ms", tol},
             {"tolerated_delay_note", "per vendor spec and loss: the largest measured one-way delay such that every "
                                      "delay up to it kept every vehicle's e(t_b) within tolerance_m"},
             {"points", points}};
    std::ofstream f(o.out + "/network.json");
    f << doc.dump(2) << '\n';
  };
  for (const std::string& spec : specs) {
    for (double loss : losses) {
      std::map<double, double> e_by_delay;
      auto one = [&](double d) -> bool {
        if (stop.load()) return false;
        char tag[96];
        std::snprintf(tag, sizeof tag, "%s-d%g-j%g-l%g", spec.c_str(), d, o.jitter_ms, loss);
        bool skipped = false;
        std::string why;
        const int playout = o.playout == "auto"   ? playout_steps_for(d, o.jitter_ms, sc.dt_s)
                            : o.playout == "none" ? 0
                                                  : std::atoi(o.playout.c_str());
        Point p = run_point(o, bin, spec, d, loss, playout, o.out + "/points/" + tag, timeout_s, stop, skipped, why);
        if (skipped) {
          std::fprintf(stderr, "kairos-bench network: skipped: %s\n", why.c_str());
          rc = 4;
          return false;
        }
        ++done;
        const double el = mono_s() - t_start;
        const double eta = el / static_cast<double>(done) * static_cast<double>(planned > done ? planned - done : 0);
        if (!p.harness_ok) {
          std::fprintf(stderr, "[%zu/%zu] %s delay %g ms loss %g %%: FAILED TO RUN: %s\n", done, planned, spec.c_str(),
                       d, loss, p.j.value("error", std::string("?")).c_str());
          rc = 1;
        } else {
          e_by_delay[d] = p.e_max;
          auto mm = [&](const char* k) { return p.j[k].is_number() ? p.j[k].get<double>() * 1e3 : INFINITY; };
          std::fprintf(stderr,
                       "[%zu/%zu] %s delay %g ms (+-%g) loss %g %%, playout %d: e(t_b) max %.2f mm, RMS after t_b "
                       "%.2f mm, p99 command age %s steps%s  (%.0f s elapsed, ~%.0f s left)\n",
                       done, planned, spec.c_str(), d, o.jitter_ms, loss, playout, mm("arrival_error_max_m"),
                       mm("rms_error_after_tb_max_m"),
                       p.j["p99_age_steps"].dump().c_str(), p.j["diverged"].get<bool>() ? ", DIVERGED" : "", el, eta);
        }
        points.push_back(p.j);
        write();
        return true;
      };
      for (double d : delays)
        if (!one(d)) break;
      // Bisection between the last delay within tolerance and the first beyond.
      for (int r = 0; r < o.refine && rc != 4 && !stop.load(); ++r) {
        double lo = -1, hi = -1;
        for (const auto& [d, e] : e_by_delay) {
          if (e <= o.tolerance_m) {
            lo = d;
          } else {
            hi = d;
            break;
          }
        }
        if (lo < 0 || hi < 0 || hi - lo < 0.25) break;
        one(std::round((lo + hi) / 2 * 4) / 4);  // 0.25 ms resolution
      }
      if (rc == 4 || stop.load()) break;
      tol[spec][fmt(loss)] = tolerated(e_by_delay, o.tolerance_m);
      write();
    }
    if (rc == 4 || stop.load()) break;
  }
  write();
  if (rc == 4) return 4;
  plot("network", o.out);
  std::printf("%s/network.json\n", o.out.c_str());
  for (const auto& [spec, by_loss] : tol.items())
    for (const auto& [loss, d] : by_loss.items())
      std::printf("  %s, loss %s %%: e(t_b) <= %g mm up to a one-way delay of %s ms\n", spec.c_str(), loss.c_str(),
                  o.tolerance_m * 1e3, d.is_null() ? "(none measured)" : d.dump().c_str());
  return stop.load() ? 130 : rc;
}

}  // namespace kairos::bench
