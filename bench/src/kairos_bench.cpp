// kairos-bench: transport benchmarks of the real processes.
//
//   kairos-bench latency [--dds V] [--samples N] [--rounds R] [--security off,sign,encrypt] [--out DIR]
//     The closed loop kairos-sim <-> kairos-agent (lockstep, 1 vehicle): per
//     step the time from the sim writing VehicleState k to the sim holding
//     the agent's Command answering k (the sim's --latency-out record), and,
//     interleaved round by round (kairos, raw, raw, kairos, ...), a raw
//     ping-pong written against the vendor's own API with the same types,
//     QoS and process layout (kairos-bench-raw-<vendor>). Then Cyclone's
//     ddsperf ping/pong as an outside reference. Writes DIR/latency.json,
//     DIR/latency_samples.csv, DIR/latency_cdf.png.
//     --security: the kairos side at each DDS Security level (interleaved in
//     every round; by_security in latency.json); the raw side stays plain.
//
//   kairos-bench scale [--dds V] [--agents 1,2,4,...] [--mode lockstep|realtime] [--transport udp,shm]
//                      [--security L,...] [--discovery M,...] [--record [--record-pairs P]] [--raw] [--out DIR]
//     For each N: `kairos run scenarios/catch.yaml --agents N --dds V --mode M
//     --no-plot --out DIR/N`, sampling VmRSS of the kairos-agent processes,
//     at every transport x security level x discovery mode; scale_points()
//     lists the runs of a command line. Writes DIR/scale.json and
//     DIR/scale.png. --security: each level with `kairos run --secure`, points
//     carry "security" and rtf_ratio_over_off. --record: the plain point of
//     the first transport and discovery mode again with --record
//     (DIR/N-record): RTF ratio, MB per vehicle-second; --record-pairs P:
//     P (record, plain) pairs alternating, the median of their ratios.
//     --raw: the bare prototype after each transport's first point.
//
//   kairos-bench network [--dds cyclone,fastdds] [--delays-ms 0,1,2,5,10,20,50] [--loss-pct 0,1,5] [--out DIR]
//                        [--jitter-ms J] [--controller smc_tbg|lee] [--playout auto|none|N]
//     The realtime catch over network namespaces with delay and loss on the
//     sim's link (network.cpp; root). Writes DIR/network.json, DIR/network.png.
//
// Exit codes: 0 ok, 1 a run failed its criteria (figures still written),
// 2 a benchmark could not run, 3 usage, 4 network: skipped (no root or no
// network namespaces; one line says which), 130 interrupted.
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "kairos/dds/transport.hpp"
#include "kairos/security/security.hpp"
#include "shm.hpp"
#include "network.hpp"
#include "proc.hpp"

#ifndef KAIROS_SOURCE_DIR
#define KAIROS_SOURCE_DIR "."
#endif

namespace kb = kairos::bench;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

using kb::absolute;
using kb::executable;
using kb::file_exists;
using kb::plot;
using kb::tail_of;

std::string default_scenario() {
  const std::vector<std::string> candidates{"scenarios/catch.yaml", std::string(KAIROS_SOURCE_DIR) + "/scenarios/catch.yaml"};
  for (const std::string& p : candidates)
    if (file_exists(p)) return p;
  return "scenarios/catch.yaml";
}

// DDS domain ids: each run takes the next id of --domain-base ..
// --domain-base + --domain-count - 1, cycling (the runs of one benchmark are
// sequential). The test that runs a benchmark passes a range reserved for it
// alone (tests/CMakeLists.txt), so concurrent tests never share a domain.
struct DomainRange {
  int base = 200, count = 33, next = 0;  // default 200..232, above the test suite's ids
};
DomainRange g_domains;
// A secure run needs an id <= security::kMaxSecureDomainId (main() refuses a
// range without one when --security asks for a protected level).
int fresh_domain(bool secure = false) {
  for (int i = 0; i < g_domains.count; ++i) {
    const int d = g_domains.base + g_domains.next;
    g_domains.next = (g_domains.next + 1) % g_domains.count;
    if (!secure || d <= kairos::security::kMaxSecureDomainId) return d;
  }
  return g_domains.base;
}

// --security off,sign,encrypt: the DDS Security levels a benchmark compares,
// interleaved in one run. Each protected level runs with a PKI that
// `kairos security init --protection L` (security::init) writes under the
// output directory; "off" is the plain run.
std::vector<std::string> parse_security(const std::string& list) {
  std::vector<std::string> v;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    if (item != "off" && item != "sign" && item != "encrypt")
      throw std::invalid_argument("--security '" + list + "': each level must be off, sign or encrypt (e.g. off,sign,encrypt)");
    if (std::find(v.begin(), v.end(), item) != v.end())
      throw std::invalid_argument("--security '" + list + "' names " + item + " twice");
    v.push_back(item);
  }
  if (v.empty()) throw std::invalid_argument("--security is empty: give off, sign, encrypt or a list of them");
  return v;
}
bool any_secure(const std::vector<std::string>& levels) {
  return std::any_of(levels.begin(), levels.end(), [](const std::string& l) { return l != "off"; });
}
// The security directory of each level ("" for off) for `agents` vehicles,
// made in out/pki-<level>. Throws security::ConfigError.
std::map<std::string, std::string> make_pkis(const std::vector<std::string>& levels, const std::string& out,
                                             std::size_t agents) {
  std::map<std::string, std::string> dirs;
  for (const std::string& l : levels) {
    if (l == "off") {
      dirs[l] = "";
      continue;
    }
    kairos::security::InitOptions io;
    io.dir = absolute(out) + "/pki-" + l;
    io.agents = agents;
    io.days = 2;  // made afresh for every benchmark run
    io.protection = l == "sign" ? kairos::security::Protection::Sign : kairos::security::Protection::Encrypt;
    kairos::security::init(io);
    dirs[l] = io.dir;
  }
  return dirs;
}
// The rtps_protection_kind the governance document of `dir` declares (what
// the processes actually ran with), "NONE" for a plain run.
std::string protection_kind(const std::string& dir) {
  if (dir.empty()) return "NONE";
  const std::string g = kb::slurp(dir + "/governance.xml");
  const std::string tag = "<rtps_protection_kind>";
  const auto p = g.find(tag);
  if (p == std::string::npos) return "?";
  const auto e = g.find('<', p + tag.size());
  return g.substr(p + tag.size(), e - p - tag.size());
}

struct Pct {
  double p50 = 0, p90 = 0, p99 = 0, max = 0, mean = 0;
  std::size_t n = 0;
};
// Nearest-rank percentiles of samples in ns, reported in us.
Pct percentiles(std::vector<std::int64_t> v) {
  Pct p;
  p.n = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    std::size_t i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
    i = std::clamp<std::size_t>(i, 1, v.size());
    return static_cast<double>(v[i - 1]) * 1e-3;
  };
  p.p50 = at(0.50);
  p.p90 = at(0.90);
  p.p99 = at(0.99);
  p.max = static_cast<double>(v.back()) * 1e-3;
  double s = 0;
  for (auto x : v) s += static_cast<double>(x);
  p.mean = s / static_cast<double>(v.size()) * 1e-3;
  return p;
}
json pct_json(const Pct& p) {
  return json{{"p50", p.p50}, {"p90", p.p90}, {"p99", p.p99}, {"max", p.max}, {"mean", p.mean}, {"n", p.n}};
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

// ============================================================== latency ====

struct LatencyOptions {
  std::string dds = "cyclone";
  long samples = 5000;
  int rounds = 5;
  long warmup = 200;
  std::string out;
  std::string scenario;
  double ddsperf_s = 5.0;
  double timeout_s = 120.0;
  bool keep_runs = true;
  std::string security = "off";  // levels of the kairos side (parse_security); the raw side is always plain
};

// A copy of the scenario whose run yields `steps_wanted` lockstep steps
// (duration = steps * dt; t_b and the capture window scaled inside it), with
// a thin trajectory log. Only the latency is of interest, not the flight.
std::string short_scenario(const std::string& src, const std::string& dst, long steps_wanted, std::string& err) {
  std::ifstream f(src);
  if (!f) {
    err = "cannot read scenario " + src;
    return "";
  }
  double dt = 0.001;
  std::vector<std::string> lines;
  std::string l;
  while (std::getline(f, l)) lines.push_back(l);
  for (const auto& x : lines) {
    const auto p = x.find("dt_s:");
    if (p != std::string::npos) dt = std::atof(x.c_str() + p + 5);
  }
  const double dur = static_cast<double>(steps_wanted) * dt;
  auto set = [&](std::string& line, const std::string& key, double v) {
    const auto p = line.find(key + ":");
    if (p == std::string::npos) return false;
    const auto hash = line.find('#', p);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6f", v);
    line = line.substr(0, p) + key + ": " + buf + (hash != std::string::npos ? "   " + line.substr(hash) : "");
    return true;
  };
  for (auto& x : lines) {
    set(x, "duration_s", dur) || set(x, "t_b_s", std::min(dur * 0.5, 5.0)) || set(x, "capture_s", dur * 0.25) ||
        set(x, "log_hz", 10.0) || set(x, "start_s", dur * 0.5);
  }
  std::ofstream o(dst);
  for (const auto& x : lines) o << x << '\n';
  if (!o) {
    err = "cannot write " + dst;
    return "";
  }
  return dst;
}

bool sim_has_latency_out(const std::string& bin) {
  const std::string tmp = "/tmp/kairos-bench-simhelp-" + std::to_string(getpid()) + ".txt";
  kb::Child c({bin + "/kairos-sim", "--help"}, tmp);
  c.wait_for(10s);
  const bool yes = kb::slurp(tmp).find("--latency-out") != std::string::npos;
  unlink(tmp.c_str());
  return yes;
}

struct RunResult {
  bool ok = false;
  std::string error;
  std::vector<std::int64_t> rtt_ns;
  std::vector<std::uint64_t> steps;
};

// One kairos closed-loop run: sim + planner + 1 agent, lockstep; secure with
// the identities of secure_dir unless it is "".
RunResult run_kairos(const LatencyOptions& o, const std::string& bin, const std::string& scen, const std::string& dir,
                     bool latency_out, const std::string& secure_dir) {
  RunResult r;
  kb::make_dirs(dir);
  const std::string d = std::to_string(fresh_domain(!secure_dir.empty()));
  const std::string csv = dir + "/latency.csv";
  std::vector<std::string> sim{bin + "/kairos-sim", "--scenario", scen, "--agents", "1", "--mode", "lockstep",
                               "--dds", o.dds, "--domain", d, "--out", dir};
  if (latency_out) sim.insert(sim.end(), {"--latency-out", csv});
  std::vector<std::string> planner{bin + "/kairos-planner", "--scenario", scen, "--agents", "1", "--dds", o.dds, "--domain", d,
                                   "--out", dir};
  std::vector<std::string> agent{bin + "/kairos-agent", "--id", "0", "--scenario", scen, "--dds", o.dds, "--domain", d};
  if (!secure_dir.empty())
    for (auto* a : {&sim, &planner, &agent}) a->insert(a->end(), {"--secure", secure_dir});
  kb::Child cs(sim, dir + "/sim.log");
  kb::Child cp(planner, dir + "/planner.log");
  kb::Child ca(agent, dir + "/agent.log");
  const double t_end = kb::mono_s() + o.timeout_s;
  int rc = -1;
  while (kb::mono_s() < t_end && !g_stop.load()) {
    rc = cs.wait_for(50ms);
    if (rc >= 0) break;
  }
  if (rc < 0) {
    cs.stop();
    r.error = "kairos-sim did not finish within " + std::to_string(static_cast<int>(o.timeout_s)) + " s";
  }
  ca.wait_for(3s);
  ca.stop();
  cp.wait_for(1s);
  cp.stop();
  if (rc != 0 && rc != 1) {  // 1: flight criteria (irrelevant here: shortened scenario)
    if (r.error.empty()) r.error = "kairos-sim exited " + std::to_string(rc) + ":\n" + tail_of(dir + "/sim.log");
    return r;
  }
  if (latency_out) {
    std::ifstream f(csv);
    std::string line;
    std::getline(f, line);  // header step,vehicle,rtt_ns
    while (std::getline(f, line)) {
      const auto c = split_csv_line(line);
      if (c.size() < 3) continue;
      const std::uint64_t step = std::stoull(c[0]);
      if (static_cast<long>(step) < o.warmup) continue;
      r.steps.push_back(step);
      r.rtt_ns.push_back(std::stoll(c[2]));
    }
    if (r.rtt_ns.empty()) {
      r.error = "no samples in " + csv;
      return r;
    }
  }
  r.ok = true;
  return r;
}

RunResult run_raw(const LatencyOptions& o, const std::string& bin, long samples, const std::string& dir) {
  RunResult r;
  kb::make_dirs(dir);
  const std::string exe = bin + "/kairos-bench-raw-" + o.dds;
  const std::string d = std::to_string(fresh_domain());
  const std::string csv = dir + "/raw.csv";
  const std::string n = std::to_string(samples), w = std::to_string(o.warmup), t = std::to_string(o.timeout_s);
  kb::Child pong({exe, "--role", "pong", "--id", "0", "--domain", d, "--samples", n, "--warmup", w, "--timeout-s", t},
                dir + "/pong.log");
  kb::Child ping({exe, "--role", "ping", "--domain", d, "--samples", n, "--warmup", w, "--timeout-s", t, "--out", csv},
                 dir + "/ping.log");
  int rc = -1;
  const double t_end = kb::mono_s() + o.timeout_s + 5;
  while (kb::mono_s() < t_end && !g_stop.load()) {
    rc = ping.wait_for(50ms);
    if (rc >= 0) break;
  }
  if (rc < 0) ping.stop();
  pong.wait_for(2s);
  pong.stop();
  if (rc != 0) {
    r.error = exe + " ping exited " + std::to_string(rc) + ":\n" + tail_of(dir + "/ping.log");
    return r;
  }
  std::ifstream f(csv);
  std::string line;
  std::getline(f, line);
  while (std::getline(f, line)) {
    const auto c = split_csv_line(line);  // step,vehicle,rtt_ns
    if (c.size() < 3) continue;
    r.steps.push_back(std::stoull(c[0]));
    r.rtt_ns.push_back(std::stoll(c[2]));
  }
  r.ok = !r.rtt_ns.empty();
  if (!r.ok) r.error = "no samples in " + csv;
  return r;
}

// Cyclone's ddsperf: "ping size S" against "pong" in another process. It
// prints half the round trip; we keep its last (steady) report.
json run_ddsperf(const LatencyOptions& o, const std::string& dir) {
  const std::string exe = "/usr/bin/ddsperf";
  if (!executable(exe)) return json{{"available", false}, {"note", "/usr/bin/ddsperf not installed (cyclonedds-tools)"}};
  const std::string d = std::to_string(fresh_domain());
  char dur[32];
  std::snprintf(dur, sizeof dur, "%.0f", std::max(2.0, o.ddsperf_s));
  kb::Child pong({exe, "-i", d, "-D", dur, "pong"}, dir + "/ddsperf_pong.log");
  kb::Child ping({exe, "-i", d, "-D", dur, "ping", "size", "136"}, dir + "/ddsperf_ping.log");
  const auto grace = std::chrono::milliseconds(static_cast<long>((std::atof(dur) + 10) * 1000));
  int rc = ping.wait_for(grace);
  if (rc < 0) rc = ping.stop();
  pong.wait_for(2s);
  pong.stop();
  std::ifstream f(dir + "/ddsperf_ping.log");
  std::string line, last;
  int reports = 0;
  while (std::getline(f, line))
    if (line.find(" 50% ") != std::string::npos && line.find("size") != std::string::npos) {
      last = line;
      ++reports;
    }
  json j{{"available", true}, {"command", "ddsperf -i D -D " + std::string(dur) + " ping size 136 / ddsperf -i D pong"},
         {"exit_code", rc}, {"reports", reports}};
  if (last.empty()) {
    j["note"] = "no latency report in ddsperf output";
    return j;
  }
  auto field = [&](const std::string& key) -> double {
    const auto p = last.find(" " + key + " ");
    if (p == std::string::npos) return NAN;
    return std::atof(last.c_str() + p + key.size() + 2);
  };
  const double h50 = field("50%"), h90 = field("90%"), h99 = field("99%"), hmax = field("max"), hmean = field("mean");
  j["last_report"] = last;
  j["half_rtt_us"] = {{"p50", h50}, {"p90", h90}, {"p99", h99}, {"max", hmax}, {"mean", hmean}};
  j["rtt_us_approx"] = {{"p50", 2 * h50}, {"p90", 2 * h90}, {"p99", 2 * h99}};
  j["note"] = "ddsperf prints half the round trip (KS topic, 136-byte payload, keep-last 1 reliable, listener); "
              "rtt_us_approx = 2 x its percentiles (percentiles of halves, not of sums)";
  return j;
}

int cmd_latency(const LatencyOptions& o_in) {
  LatencyOptions o = o_in;
  const std::string bin = kb::self_dir();
  if (o.out.empty()) o.out = "bench-out/latency-" + o.dds;
  if (!kb::make_dirs(o.out)) {
    std::fprintf(stderr, "kairos-bench: cannot create %s\n", o.out.c_str());
    return 3;
  }
  const std::vector<std::string> needed{"kairos-sim", "kairos-agent", "kairos-planner", "kairos-bench-raw-" + o.dds};
  for (const std::string& exe : needed) {
    if (!executable(bin + "/" + exe)) {
      std::fprintf(stderr, "kairos-bench: %s/%s not built (build the targets kairos-sim kairos-agent kairos-planner %s)\n",
                   bin.c_str(), exe.c_str(), ("kairos-bench-raw-" + o.dds).c_str());
      return 2;
    }
  }
  const std::vector<std::string> levels = parse_security(o.security);
  const std::map<std::string, std::string> pki = make_pkis(levels, o.out, 1);
  const bool latency_out = sim_has_latency_out(bin);
  if (!latency_out)
    std::fprintf(stderr, "kairos-bench: kairos-sim has no --latency-out: kairos figures come from the RTT histogram in "
                         "metrics.json (1 us bins), no per-sample CDF\n");
  const long per_round = std::max<long>(1, (o.samples + o.rounds - 1) / o.rounds);
  std::string err;
  const std::string scen = short_scenario(o.scenario, absolute(o.out) + "/latency_scenario.yaml", per_round + o.warmup, err);
  if (scen.empty()) {
    std::fprintf(stderr, "kairos-bench: %s\n", err.c_str());
    return 3;
  }
  // The sides of a round: kairos at each security level, then raw.
  std::vector<std::string> sides = levels;
  sides.push_back("raw");
  auto source = [](const std::string& side) -> std::string {
    if (side == "raw") return "raw";
    return side == "off" ? "kairos" : "kairos-" + side;
  };
  std::map<std::string, std::vector<std::int64_t>> all;   // per side
  std::map<std::string, json> hist_fallback;              // per level: arrays of metrics.json percentiles
  std::ofstream samples(o.out + "/latency_samples.csv");
  samples << "source,round,step,rtt_ns\n";
  json rounds = json::array();
  for (int r = 0; r < o.rounds && !g_stop.load(); ++r) {
    // Alternate the order (K R, R K, K R, ...; with several levels K1 K2 R, R K2 K1, ...) so that drift cancels.
    std::vector<std::string> order = sides;
    if (r % 2 == 1) std::reverse(order.begin(), order.end());
    for (const std::string& side : order) {
      const bool do_kairos = side != "raw";
      const std::string src = source(side);
      const std::string rd = o.out + "/runs/" + std::to_string(r) + "-" + src;
      std::fprintf(stderr, "kairos-bench latency %s: round %d/%d %s (%ld samples)...\n", o.dds.c_str(), r + 1, o.rounds,
                   src.c_str(), per_round);
      const RunResult res = do_kairos ? run_kairos(o, bin, scen, rd, latency_out, pki.at(side)) : run_raw(o, bin, per_round, rd);
      if (!res.ok) {
        std::fprintf(stderr, "kairos-bench: %s round %d failed: %s\n", src.c_str(), r + 1, res.error.c_str());
        return 2;
      }
      all[side].insert(all[side].end(), res.rtt_ns.begin(), res.rtt_ns.end());
      for (std::size_t i = 0; i < res.rtt_ns.size(); ++i)
        samples << src << ',' << r << ',' << res.steps[i] << ',' << res.rtt_ns[i] << '\n';
      const Pct p = percentiles(res.rtt_ns);
      json jr{{"round", r}, {"source", src}, {"rtt_us", pct_json(p)}};
      if (do_kairos) jr["security"] = side;
      if (do_kairos && !latency_out) {
        std::ifstream mf(rd + "/metrics.json");
        const json m = json::parse(mf, nullptr, false);
        if (!m.is_discarded())
          jr["metrics_rtt_us"] = {{"p50", m.value("command_rtt_p50_us", 0.0)}, {"p99", m.value("command_rtt_p99_us", 0.0)},
                                  {"max", m.value("command_rtt_max_us", 0.0)}};
        hist_fallback[side].push_back(jr["metrics_rtt_us"]);
      }
      rounds.push_back(jr);
      std::fprintf(stderr, "  -> p50 %.1f us p99 %.1f us\n", p.p50, p.p99);
    }
  }
  samples.close();
  if (g_stop.load()) return 130;
  std::fprintf(stderr, "kairos-bench latency: ddsperf reference...\n");
  const json dp = run_ddsperf(o, o.out);
  const Pct pr = percentiles(all["raw"]);
  // The kairos side at one level: percentiles, and ratios to raw (and to the plain kairos side when "off" ran).
  auto kairos_rtt = [&](const std::string& level) -> json {
    if (latency_out) return pct_json(percentiles(all[level]));
    // Fallback: median over rounds of the sim's histogram percentiles.
    auto med = [&](const char* key) {
      std::vector<double> v;
      for (const auto& h : hist_fallback[level]) v.push_back(h.value(key, 0.0));
      std::sort(v.begin(), v.end());
      return v.empty() ? 0.0 : v[v.size() / 2];
    };
    return {{"p50", med("p50")}, {"p90", nullptr}, {"p99", med("p99")}, {"max", med("max")},
            {"source", "metrics.json command_rtt_*_us (sim histogram), median over rounds"}};
  };
  json by_security = json::array();
  for (const std::string& l : levels) {
    const json k = kairos_rtt(l);
    json e{{"security", l}, {"protection_kind", protection_kind(pki.at(l))}, {"kairos_rtt_us", k},
           {"samples_kairos", all[l].size()},
           {"ratio_p50", pr.p50 > 0 ? k["p50"].get<double>() / pr.p50 : 0.0},
           {"ratio_p99", pr.p99 > 0 ? k["p99"].get<double>() / pr.p99 : 0.0}};
    if (pki.count("off") && l != "off") {
      const json off = kairos_rtt("off");
      e["ratio_p50_over_off"] = k["p50"].get<double>() / off["p50"].get<double>();
      e["ratio_p99_over_off"] = k["p99"].get<double>() / off["p99"].get<double>();
    }
    by_security.push_back(e);
  }
  // The top-level kairos figures are those of the first --security level.
  const json& first = by_security[0];
  json j;
  j["dds"] = o.dds;
  j["security"] = first["security"];
  j["samples"] = std::min<std::size_t>(first["samples_kairos"].get<std::size_t>(), pr.n);
  j["samples_kairos"] = first["samples_kairos"];
  j["samples_raw"] = pr.n;
  j["rounds"] = o.rounds;
  j["warmup_per_run"] = o.warmup;
  j["kairos_rtt_us"] = first["kairos_rtt_us"];
  j["raw_rtt_us"] = pct_json(pr);
  j["ratio_p50"] = first["ratio_p50"];
  j["ratio_p99"] = first["ratio_p99"];
  j["targets"] = {{"ratio_p50_max", 1.25}, {"ratio_p99_max", 1.5},
                  {"ratio_p50_met", j["ratio_p50"].get<double>() <= 1.25},
                  {"ratio_p99_met", j["ratio_p99"].get<double>() <= 1.5}};
  j["by_security"] = by_security;
  j["per_round"] = rounds;
  j["ddsperf"] = dp;
  j["method"] = "kairos: kairos-sim + kairos-planner + kairos-agent (answering on the state reader callback), lockstep, 1 vehicle; "
                "rtt = sim's listener receive time of Command k - VehicleState k stamp_ns (CLOCK_MONOTONIC at write). "
                "raw: kairos-bench-raw-" + o.dds + " ping/pong, same types/QoS/layout, always without DDS Security "
                "(by_security ratios compare the kairos side at each level with the plain raw side). "
                "Rounds alternate order; top-level kairos figures are the first --security level's.";
  j["host"] = {{"nproc", std::thread::hardware_concurrency()}};
  {
    std::ofstream f(o.out + "/latency.json");
    f << j.dump(2) << '\n';
  }
  for (const json& e : by_security)
    std::fprintf(stderr, "kairos-bench latency %s, security %s: kairos p50 %.1f p99 %.1f us, raw p50 %.1f p99 %.1f us, ratio p50 %.2f p99 %.2f\n",
                 o.dds.c_str(), e["security"].get<std::string>().c_str(), e["kairos_rtt_us"]["p50"].get<double>(),
                 e["kairos_rtt_us"]["p99"].get<double>(), pr.p50, pr.p99, e["ratio_p50"].get<double>(),
                 e["ratio_p99"].get<double>());
  if (latency_out) plot("latency", o.out);
  std::printf("%s/latency.json\n", o.out.c_str());
  return 0;
}

// ================================================================ scale ====

// Cumulative kernel counters of one run's processes at one instant (sums over
// the live sims, resp. agents) and of the network namespace.
struct FlightSample {
  double t = 0;
  std::size_t sims = 0, agents = 0;
  kb::ProcCounters sim, agent;
  kb::NetCounters net;
};

FlightSample flight_sample(const std::vector<pid_t>& sims, const std::vector<pid_t>& agents) {
  FlightSample s;
  s.t = kb::mono_s();
  auto add = [](kb::ProcCounters& sum, const std::vector<pid_t>& pids) {
    std::size_t live = 0;
    for (pid_t p : pids) {
      const kb::ProcCounters c = kb::proc_counters(p);
      if (!c.ok) continue;
      ++live;
      sum.cpu_s += c.cpu_s;
      sum.voluntary += c.voluntary;
      sum.involuntary += c.involuntary;
    }
    sum.ok = live > 0;
    return live;
  };
  s.sims = add(s.sim, sims);
  s.agents = add(s.agent, agents);
  s.net = kb::net_counters();
  return s;
}

// What one step of the flight costs, per process kind: the difference of the
// counters over the last `wall_s` seconds (the sim's flight time, metrics.json)
// before the last sample at which the sim and all N agents were alive. The
// samples are 200 ms apart, so the window may reach up to 200 ms into the
// start handshake; CPU time has the kernel's tick resolution (10 ms). UDP
// datagrams and lo bytes are the namespace's: the run's own only when it has
// the namespace to itself (unshare -rn), else they include the host's traffic.
json flight_costs(const std::vector<FlightSample>& series, int n, double wall_s, double steps) {
  std::size_t end = series.size();
  for (std::size_t i = series.size(); i-- > 0;)
    if (series[i].sims >= 1 && static_cast<int>(series[i].agents) == n) {
      end = i;
      break;
    }
  if (end == series.size() || wall_s <= 0 || steps <= 0) return nullptr;
  std::size_t begin = end;
  while (begin > 0 && series[end].t - series[begin].t < wall_s && series[begin - 1].agents == series[end].agents) --begin;
  const FlightSample &a = series[begin], &b = series[end];
  const double window = b.t - a.t;
  if (window <= 0) return nullptr;
  // Steps flown in the window (the flight is wall_s long and has `steps` steps).
  const double k = steps * std::min(1.0, window / wall_s);
  const double vs = k * n;
  json j{{"window_s", window}, {"steps_in_window", k}};
  j["sim_cpu_us_per_step"] = (b.sim.cpu_s - a.sim.cpu_s) / k * 1e6;
  j["sim_cpu_us_per_vehicle_step"] = (b.sim.cpu_s - a.sim.cpu_s) / vs * 1e6;
  j["agent_cpu_us_per_vehicle_step"] = (b.agent.cpu_s - a.agent.cpu_s) / vs * 1e6;
  j["sim_voluntary_cs_per_step"] = static_cast<double>(b.sim.voluntary - a.sim.voluntary) / k;
  j["sim_involuntary_cs_per_step"] = static_cast<double>(b.sim.involuntary - a.sim.involuntary) / k;
  j["agent_voluntary_cs_per_vehicle_step"] = static_cast<double>(b.agent.voluntary - a.agent.voluntary) / vs;
  j["agent_involuntary_cs_per_vehicle_step"] = static_cast<double>(b.agent.involuntary - a.agent.involuntary) / vs;
  j["cpu_busy_fraction_of_host"] =  // of the whole host: both kinds' CPU over the window on nproc cores
      ((b.sim.cpu_s - a.sim.cpu_s) + (b.agent.cpu_s - a.agent.cpu_s)) / window /
      static_cast<double>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN)));
  if (a.net.udp_out >= 0 && b.net.udp_out >= 0)
    j["udp_datagrams_per_step"] = static_cast<double>(b.net.udp_out - a.net.udp_out) / k;
  if (a.net.lo_tx_bytes >= 0 && b.net.lo_tx_bytes >= 0) {
    j["lo_bytes_per_step"] = static_cast<double>(b.net.lo_tx_bytes - a.net.lo_tx_bytes) / k;
    j["lo_packets_per_step"] = static_cast<double>(b.net.lo_tx_packets - a.net.lo_tx_packets) / k;
  }
  return j;
}

// The bare prototype (kairos-bench-raw-<vendor> ping --vehicles N and N pong
// processes): lockstep when period_us == 0 (its real-time factor at dt = 1 ms
// and match time), else real time with one step per period_us (late fraction).
// transport shm: Cyclone with its SharedMemory element on (the iceoryx
// service of that domain, as kairos), Fast DDS with its builtin SHM + UDPv4.
json raw_baseline(const std::string& dds, const std::string& bin, int n, long steps, long period_us, double timeout_s,
                  const std::string& dir, const std::string& transport) {
  kb::make_dirs(dir);
  const std::string exe = bin + "/kairos-bench-raw-" + dds;
  if (!executable(exe)) return json{{"error", exe + " not built"}};
  const int domain = fresh_domain();
  const std::string d = std::to_string(domain);
  const std::string ns = std::to_string(steps), t = std::to_string(timeout_s);
  const bool shm = transport == "shm";
  std::vector<std::string> extra;
  if (shm && dds == "fastdds") extra.push_back("--shm");
  if (shm && dds == "cyclone")
    ::setenv("CYCLONEDDS_URI",
             ("<CycloneDDS><Domain Id=\"any\"><SharedMemory><Enable>true</Enable><Prefix>" + kairos::dds::shm_service(domain) +
              "</Prefix><LogLevel>warn</LogLevel></SharedMemory></Domain></CycloneDDS>")
                 .c_str(),
             1);
  std::vector<kb::Child> pongs;
  for (int i = 0; i < n; ++i) {
    std::vector<std::string> a{exe, "--role", "pong", "--id", std::to_string(i), "--domain", d, "--samples",
                               ns, "--warmup", "0", "--timeout-s", t};
    a.insert(a.end(), extra.begin(), extra.end());
    pongs.emplace_back(a, i < 4 ? dir + "/pong" + std::to_string(i) + ".log" : std::string());
  }
  std::vector<std::string> pa{exe, "--role", "ping", "--vehicles", std::to_string(n), "--domain", d, "--samples", ns, "--warmup", "0",
                              "--timeout-s", t, "--period-us", std::to_string(period_us), "--out", dir + "/raw.csv"};
  pa.insert(pa.end(), extra.begin(), extra.end());
  kb::Child ping(pa, dir + "/ping.log");
  if (shm && dds == "cyclone") ::unsetenv("CYCLONEDDS_URI");
  int rc = -1;
  const double t_end = kb::mono_s() + timeout_s + 5;
  std::vector<pid_t> pong_pids;
  for (auto& p : pongs) pong_pids.push_back(p.pid());
  std::vector<FlightSample> series;  // the ping as "sim", the pongs as "agents"
  while (kb::mono_s() < t_end && !g_stop.load()) {
    series.push_back(flight_sample({ping.pid()}, pong_pids));
    rc = ping.wait_for(100ms);
    if (rc >= 0) break;
  }
  if (rc < 0) ping.stop();
  for (auto& p : pongs) p.wait_for(100ms);
  pongs.clear();  // stops the rest
  std::ifstream f(dir + "/raw.csv.json");
  json j = json::parse(f, nullptr, false);
  unlink((dir + "/raw.csv").c_str());  // per-sample rows of the scale baseline are not kept (size)
  if (rc != 0 || j.is_discarded()) return json{{"error", "raw ping exited " + std::to_string(rc)}, {"log", tail_of(dir + "/ping.log")}};
  j["flight"] = flight_costs(series, n, j.value("wall_s", 0.0), static_cast<double>(steps));  // sim = ping, agent = pong
  return j;
}

struct ScaleOptions {
  std::string dds = "cyclone";
  std::string agents = "1,2,4,8,16,32,64";
  std::string mode = "lockstep";
  std::string out;
  std::string scenario;
  double point_timeout_s = 900.0;
  double rate = 1.0;
  bool raw = false;
  std::string security = "off";  // levels (parse_security), each N runs at every one
  bool record = false;  ///< also each plain N with --record: real-time factor with/without, file size
  std::string discovery;  ///< comma-separated kairos run --discovery modes, each N at every one ("" = the default)
  int record_pairs = 1;  ///< --record: (record, plain) pairs per N, alternating; the ratio is their median
  std::string transport = "udp";  ///< --transport list: each N (and its raw baseline) at every one
};

// One run of `kairos-bench scale`. Each Kairos point is one row of
// scale.json; the PlainAgain, Record and Bare runs listed after it add to
// that row.
enum class Run {
  Kairos,      // `kairos run` at the point's transport, security and discovery
  PlainAgain,  // `kairos run` plain again: the reference of the Record after it (the second --record-pairs on)
  Record,      // `kairos run --record`, one of --record-pairs (plain: kairos run refuses --record with --secure)
  Bare,        // the bare prototype (kairos-bench-raw-<vendor>, always plain) at the same N, mode and transport
};
struct ScalePoint {
  Run run = Run::Kairos;
  int n = 1;
  std::string dds, mode;          // cyclone | fastdds; lockstep | realtime
  std::string transport = "udp";  // udp | shm
  std::string security = "off";   // off | sign | encrypt
  std::string discovery;          // kairos run --discovery mode; "" = its default
  std::string dir;                // the run's output directory
};

// Every run of one command line, in the order they run: per N, transport,
// security level and discovery mode a Kairos point; after the plain point of
// the first transport and first discovery mode the --record pairs (record,
// then plain and record again: each ratio against the plain run just before
// it, as a shared host drifts); after each transport's first point (first
// security level, first discovery mode) the --raw bare prototype.
std::vector<ScalePoint> scale_points(const ScaleOptions& o, const std::vector<int>& ns, const std::vector<std::string>& transports,
                                     const std::vector<std::string>& levels, const std::vector<std::string>& discs) {
  std::vector<ScalePoint> pts;
  for (int n : ns)
    for (const std::string& tr : transports)
      for (const std::string& level : levels)
        for (std::size_t di = 0; di < discs.size(); ++di) {
          const std::string at = o.out + "/" + std::to_string(n), tr_suffix = tr == "udp" ? "" : "-" + tr;
          const ScalePoint k{Run::Kairos, n, o.dds, o.mode, tr, level, discs[di],
                             at + tr_suffix + (level == "off" ? "" : "-" + level) +
                                 (discs[di].empty() ? "" : "-" + discs[di] + std::to_string(di))};
          auto plain = [&](Run run, const std::string& dir) { return ScalePoint{run, n, o.dds, o.mode, tr, "off", k.discovery, dir}; };
          pts.push_back(k);
          if (o.record && level == "off" && di == 0 && tr == transports.front())
            for (int j = 0; j < o.record_pairs; ++j) {
              if (j > 0) pts.push_back(plain(Run::PlainAgain, at + "-plain" + std::to_string(j)));
              pts.push_back(plain(Run::Record, at + "-record" + (j > 0 ? std::to_string(j) : "")));
            }
          if (o.raw && level == levels.front() && di == 0) pts.push_back(plain(Run::Bare, at + "/raw" + tr_suffix));
        }
  return pts;
}

// One `kairos run` of point pt (Kairos, PlainAgain or Record); secure with the
// identities of secure_dir unless it is "".
json scale_point(const ScaleOptions& o, const std::string& bin, const ScalePoint& pt, const std::string& secure_dir,
                 bool& timed_out) {
  const int n = pt.n;
  const std::string& dir = pt.dir;
  timed_out = false;
  kb::make_dirs(dir);
  std::vector<std::string> argv{bin + "/kairos", "run", o.scenario, "--agents", std::to_string(n), "--dds", pt.dds,
                                "--mode", pt.mode, "--domain", std::to_string(fresh_domain(!secure_dir.empty())),
                                "--no-plot", "--out", dir, "--transport", pt.transport};
  if (pt.mode == "realtime") argv.insert(argv.end(), {"--rate", std::to_string(o.rate)});
  if (!secure_dir.empty()) argv.insert(argv.end(), {"--secure", secure_dir});
  if (pt.run == Run::Record) argv.push_back("--record");
  if (!pt.discovery.empty()) argv.insert(argv.end(), {"--discovery", pt.discovery});
  const double t0 = kb::mono_s();
  kb::Child run(argv, dir + ".kairos.log");
  std::map<pid_t, long> peak_kb;        // per agent pid: max VmRSS
  std::map<pid_t, double> sum_kb;       // per agent pid: sum of samples
  std::map<pid_t, long> count;
  std::map<pid_t, long> anon_peak_kb, pss_peak_kb;  // private (anonymous) pages; proportional share
  long sim_peak_kb = 0;
  std::vector<FlightSample> series;  // cumulative counters, for the flight window (flight_costs)
  int sample_no = 0;
  double first_all_agents_s = -1;
  int rc = -1;
  double next_progress = t0 + 10;
  while (!g_stop.load()) {
    rc = run.wait_for(200ms);
    if (rc >= 0) break;
    const auto agents = kb::children_named(run.pid(), "kairos-agent");
    if (first_all_agents_s < 0 && static_cast<int>(agents.size()) == n) first_all_agents_s = kb::mono_s() - t0;
    for (pid_t p : agents) {
      const long kb_ = kb::vm_rss_kb(p);
      if (kb_ <= 0) continue;
      peak_kb[p] = std::max(peak_kb[p], kb_);
      sum_kb[p] += static_cast<double>(kb_);
      ++count[p];
      anon_peak_kb[p] = std::max(anon_peak_kb[p], kb::status_kb(p, "RssAnon"));
      if (sample_no % 5 == 0) pss_peak_kb[p] = std::max(pss_peak_kb[p], kb::pss_kb(p));  // smaps_rollup costs more: 1 Hz
    }
    ++sample_no;
    const auto sims = kb::children_named(run.pid(), "kairos-sim");
    for (pid_t p : sims) sim_peak_kb = std::max(sim_peak_kb, kb::vm_rss_kb(p));
    series.push_back(flight_sample(sims, agents));
    const double now = kb::mono_s();
    if (now - t0 > o.point_timeout_s) {
      timed_out = true;
      run.stop(5000ms);
      break;
    }
    if (now >= next_progress) {
      std::fprintf(stderr, "kairos-bench scale %s %s: N=%d running for %.0f s (%zu agent processes)\n", pt.dds.c_str(),
                   pt.mode.c_str(), n, now - t0, agents.size());
      next_progress += 10;
    }
  }
  if (g_stop.load()) run.stop();
  const double wall = kb::mono_s() - t0;
  json p{{"agents", n}, {"mode", pt.mode}, {"dds", pt.dds}, {"exit_code", rc}, {"launcher_wall_s", wall},
         {"discovery", pt.discovery.empty() ? "default" : pt.discovery}};
  p["command"] = argv;
  double avg_peak = 0, max_peak = 0, avg_mean = 0;
  for (const auto& [pid, pk] : peak_kb) {
    avg_peak += static_cast<double>(pk);
    max_peak = std::max(max_peak, static_cast<double>(pk));
    avg_mean += sum_kb[pid] / static_cast<double>(std::max<long>(1, count[pid]));
  }
  const double na = static_cast<double>(std::max<std::size_t>(1, peak_kb.size()));
  p["rss_mb_per_agent"] = peak_kb.empty() ? json(nullptr) : json(avg_peak / na / 1024.0);  // mean over agents of peak
  p["rss_mb_per_agent_mean"] = peak_kb.empty() ? json(nullptr) : json(avg_mean / na / 1024.0);
  p["rss_mb_per_agent_max"] = peak_kb.empty() ? json(nullptr) : json(max_peak / 1024.0);
  auto mean_mb = [](const std::map<pid_t, long>& m) -> json {
    if (m.empty()) return nullptr;
    double a = 0;
    for (const auto& kv : m) a += static_cast<double>(kv.second);
    return a / static_cast<double>(m.size()) / 1024.0;
  };
  p["rss_anon_mb_per_agent"] = mean_mb(anon_peak_kb);
  p["pss_mb_per_agent"] = mean_mb(pss_peak_kb);
  p["rss_note"] = "rss_mb_per_agent: mean over agents of each agent's peak VmRSS (includes shared library pages); "
                  "rss_anon: private anonymous pages; pss: proportional set size (shared pages divided among users)";
  p["rss_mb_sim"] = sim_peak_kb > 0 ? json(static_cast<double>(sim_peak_kb) / 1024.0) : json(nullptr);
  p["agent_processes_seen"] = peak_kb.size();
  if (timed_out) {
    p["timed_out"] = true;
    p["note"] = "point exceeded " + std::to_string(static_cast<int>(o.point_timeout_s)) + " s wall; stopped";
  }
  std::ifstream mf(dir + "/metrics.json");
  const json m = json::parse(mf, nullptr, false);
  if (m.is_discarded() || !m.is_object()) {
    p["realtime_factor"] = nullptr;
    p["late_fraction"] = nullptr;
    p["p99_age_steps"] = nullptr;
    p["discovery_s"] = nullptr;
    p["success"] = false;
    p["note"] = p.value("note", std::string()) + " no metrics.json (see " + dir + "/logs)";
    return p;
  }
  p["realtime_factor"] = m.value("realtime_factor", 0.0);
  p["wall_s"] = m.value("wall_s", 0.0);
  p["sim_s"] = m.value("sim_s", 0.0);
  p["exit_reason"] = m.value("exit_reason", std::string());
  const double steps = static_cast<double>(m.value("steps", 0));
  long late = 0, missing = 0, lost = 0;
  double max_err = 0;
  bool all_within = m.contains("vehicles") && m["vehicles"].is_array() && static_cast<int>(m["vehicles"].size()) == n;
  if (m.contains("vehicles") && m["vehicles"].is_array()) {
    for (const auto& v : m["vehicles"]) {
      late += v.value("late_commands", 0L);
      missing += v.value("missing_commands", 0L);
      lost += v.value("lost", false) ? 1 : 0;
      if (!v["arrival_error_m"].is_number()) {  // null: not finite (lost / diverged)
        all_within = false;
        max_err = INFINITY;
        continue;
      }
      const double e = v["arrival_error_m"].get<double>();
      max_err = std::max(max_err, e);
      if (!(e <= 0.005)) all_within = false;
    }
  }
  const double denom = steps * n;
  p["late_fraction"] = pt.mode == "realtime" && denom > 0 ? json(static_cast<double>(late) / denom) : json(pt.mode == "realtime" ? nullptr : json(0.0));
  p["late_commands"] = late;
  p["missing_commands"] = missing;
  p["lost_vehicles"] = lost;
  p["p99_age_steps"] = m.contains("command_age_p99_steps") ? m["command_age_p99_steps"] : json(nullptr);
  p["command_rtt_p50_us"] = m.value("command_rtt_p50_us", 0.0);
  p["command_rtt_p99_us"] = m.value("command_rtt_p99_us", 0.0);
  p["discovery_s"] = m.contains("time_to_start_s") ? m["time_to_start_s"] : json(first_all_agents_s);
  p["discovery_note"] = "time_to_start_s of kairos-sim: its start until every agent matched, planned and flying";
  p["max_arrival_error_m"] = std::isfinite(max_err) ? json(max_err) : json(nullptr);
  p["flight"] = flight_costs(series, n, m.value("wall_s", 0.0), steps);
  p["success"] = all_within && !timed_out;
  p["run_success"] = m.value("success", false);
  return p;
}

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const int n = std::stoi(item);
    if (n < 1) throw std::invalid_argument("agent count < 1");
    v.push_back(n);
  }
  if (v.empty()) throw std::invalid_argument("no agent count");
  return v;
}

struct Outcome {
  json j;  // Kairos: its row; Record: its entry in the row's record_pairs; Bare: the keys it adds to the row; PlainAgain: its run
  bool timed_out = false;
};

double number(const json& j, const char* key) { return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN; }

// Runs point p and prints its line. row: the outcome of the Kairos point p
// belongs to; before: the outcome of the run just before p (a Record's plain
// reference).
Outcome run_scale_point(const ScaleOptions& o, const std::string& bin, const ScalePoint& p,
                        const std::map<std::string, std::string>& pki, const json& row, const json& before) {
  Outcome out;
  const int n = p.n;
  switch (p.run) {
    case Run::Kairos: {
      std::fprintf(stderr, "kairos-bench scale %s %s: N=%d, transport %s, security %s%s%s ...\n", p.dds.c_str(), p.mode.c_str(), n,
                   p.transport.c_str(), p.security.c_str(), p.discovery.empty() ? "" : ", discovery ", p.discovery.c_str());
      json& k = out.j = scale_point(o, bin, p, pki.at(p.security), out.timed_out);
      k["transport"] = p.transport;
      k["security"] = p.security;
      k["protection_kind"] = protection_kind(pki.at(p.security));
      std::fprintf(stderr,
                   "  N=%d: rtf %.2f, late %.4f, p99 age %.0f, rss/agent %.1f MB (max %.1f, anon %.1f, pss %.1f), discovery %.1f s, success %s%s\n",
                   n, number(k, "realtime_factor"), number(k, "late_fraction"), number(k, "p99_age_steps"), number(k, "rss_mb_per_agent"),
                   number(k, "rss_mb_per_agent_max"), number(k, "rss_anon_mb_per_agent"), number(k, "pss_mb_per_agent"),
                   number(k, "discovery_s"), k["success"].get<bool>() ? "yes" : "NO", out.timed_out ? " (TIMED OUT)" : "");
      break;
    }
    case Run::PlainAgain:
      out.j = scale_point(o, bin, p, "", out.timed_out);
      break;
    case Run::Record: {
      json& r = out.j = scale_point(o, bin, p, "", out.timed_out);
      struct stat st{};
      const double mb = ::stat((p.dir + "/run.mcap").c_str(), &st) == 0 ? static_cast<double>(st.st_size) / 1e6 : NAN;
      const double vs = number(row, "sim_s") * n;
      const double rtf = number(r, "realtime_factor"), rtf_plain = number(before, "realtime_factor");
      r["mcap_mb"] = std::isfinite(mb) ? json(mb) : json(nullptr);
      r["mb_per_vehicle_s"] = std::isfinite(mb) && vs > 0 ? json(mb / vs) : json(nullptr);
      r["rtf_plain_before"] = std::isfinite(rtf_plain) ? json(rtf_plain) : json(nullptr);
      std::fprintf(stderr, "  N=%d --record: rtf %.2f (%.2f of the plain %.2f before it), run.mcap %.1f MB, %.3f MB per vehicle-second%s\n",
                   n, rtf, rtf / rtf_plain, rtf_plain, mb, mb / vs, out.timed_out ? " (TIMED OUT)" : "");
      break;
    }
    case Run::Bare: {
      const double sim_s = number(row, "sim_s");
      const long steps = std::isfinite(sim_s) ? std::lround(sim_s * 1000.0) : 12000;
      const long period_us = p.mode == "realtime" ? std::lround(1000.0 / o.rate) : 0;  // dt 1 ms
      std::fprintf(stderr, "kairos-bench scale %s: N=%d raw %s baseline (%ld steps)...\n", p.dds.c_str(), n, p.mode.c_str(), steps);
      const json r = raw_baseline(p.dds, bin, n, steps, period_us, o.point_timeout_s, p.dir, p.transport);
      const double kairos_rtf = number(row, "realtime_factor");
      out.j = json{{"raw", r}};
      if (period_us > 0 && std::isfinite(number(r, "late_fraction"))) {
        out.j["raw_late_fraction"] = r["late_fraction"];
        std::fprintf(stderr, "  N=%d raw: late %.4f (kairos %.4f)\n", n, number(r, "late_fraction"), number(row, "late_fraction"));
      } else if (period_us == 0 && std::isfinite(number(r, "realtime_factor")) && kairos_rtf > 0) {
        out.j["raw_realtime_factor"] = r["realtime_factor"];
        out.j["rtf_ratio_kairos_over_raw"] = kairos_rtf / number(r, "realtime_factor");
        out.j["raw_matched_s"] = r.value("matched_s", 0.0);
        std::fprintf(stderr, "  N=%d raw: rtf %.2f (kairos/raw %.2f), matched in %.1f s\n", n, number(r, "realtime_factor"),
                     kairos_rtf / number(r, "realtime_factor"), r.value("matched_s", 0.0));
      } else {
        std::fprintf(stderr, "  N=%d raw baseline failed: %s\n", n, r.dump().c_str());
      }
      break;
    }
  }
  return out;
}

// The rows of scale.json from the runs done so far (done[i] is points[i]'s):
// one per Kairos point, with what the runs after it add; each protected
// level's real-time factor over the plain point of the same N, transport and
// discovery mode (rtf_ratio_over_off).
json scale_rows(const std::vector<ScalePoint>& points, const std::vector<Outcome>& done) {
  json rows = json::array();
  for (std::size_t i = 0; i < done.size(); ++i) switch (points[i].run) {
      case Run::Kairos: rows.push_back(done[i].j); break;
      case Run::Record: rows.back()["record_pairs"].push_back(done[i].j); break;
      case Run::Bare: rows.back().update(done[i].j); break;
      case Run::PlainAgain: break;  // only the reference of the Record after it
    }
  for (json& row : rows) {
    if (row.contains("record_pairs")) {  // record_rtf_ratio: the median of the pairs' ratios
      std::vector<double> ratios;
      for (const json& r : row["record_pairs"]) {
        const double rtf = number(r, "realtime_factor"), plain = number(r, "rtf_plain_before");
        if (rtf > 0 && plain > 0) ratios.push_back(rtf / plain);
      }
      std::sort(ratios.begin(), ratios.end());
      const std::size_t m = ratios.size();
      row["record"] = row["record_pairs"].front();
      if (row["record_pairs"].size() == 1) row.erase("record_pairs");
      row["record_rtf_ratios"] = ratios;
      row["record_rtf_ratio"] = m == 0 ? json(nullptr) : json(m % 2 ? ratios[m / 2] : (ratios[m / 2 - 1] + ratios[m / 2]) / 2);
    }
    if (row["security"] == "off") continue;
    for (const json& plain : rows)
      if (plain["security"] == "off" && plain["agents"] == row["agents"] && plain["transport"] == row["transport"] &&
          plain["discovery"] == row["discovery"] && number(plain, "realtime_factor") > 0 && row["realtime_factor"].is_number())
        row["rtf_ratio_over_off"] = number(row, "realtime_factor") / number(plain, "realtime_factor");
  }
  return rows;
}

int cmd_scale(const ScaleOptions& o_in) {
  ScaleOptions o = o_in;
  const std::string bin = kb::self_dir();
  if (o.out.empty()) o.out = "bench-out/scale-" + o.dds + "-" + o.mode;
  std::vector<int> ns;
  try {
    ns = parse_list(o.agents);
  } catch (const std::exception&) {
    std::fprintf(stderr, "kairos-bench: --agents '%s' is not a list like 1,2,4,8\n", o.agents.c_str());
    return 3;
  }
  if (!executable(bin + "/kairos")) {
    std::fprintf(stderr, "kairos-bench: %s/kairos not built\n", bin.c_str());
    return 2;
  }
  if (!kb::make_dirs(o.out)) {
    std::fprintf(stderr, "kairos-bench: cannot create %s\n", o.out.c_str());
    return 3;
  }
  o.scenario = absolute(o.scenario);
  std::vector<std::string> transports;
  {
    std::stringstream ss(o.transport);
    for (std::string t; std::getline(ss, t, ',');) {
      if (!kairos::dds::parse_transport(t)) {
        std::fprintf(stderr, "kairos-bench: --transport '%s': each must be udp or shm (e.g. udp,shm)\n", o.transport.c_str());
        return 3;
      }
      transports.push_back(t);
    }
    if (transports.empty()) transports.push_back("udp");
  }
  // The bare prototype's Cyclone needs a RouDi too: held for the whole command
  // (each `kairos run` takes its own lease on the same RouDi).
  std::unique_ptr<kairos::launch::shm::Lease> shm_lease;
  if (std::find(transports.begin(), transports.end(), "shm") != transports.end()) {
    std::string why;
    shm_lease = kairos::launch::shm::Lease::acquire({kairos::dds::parse_vendor(o.dds).value()}, why);
    if (!shm_lease) {
      std::fprintf(stderr, "kairos-bench: --transport shm: %s\n", why.c_str());
      return 2;
    }
  }
  const std::vector<std::string> levels = parse_security(o.security);
  std::vector<std::string> discs;  // --discovery modes, interleaved per N
  {
    std::stringstream ss(o.discovery);
    std::string item;
    while (std::getline(ss, item, ','))
      if (!item.empty()) discs.push_back(item);
    if (discs.empty()) discs.push_back("");
  }
  const std::map<std::string, std::string> pki =
      make_pkis(levels, o.out, static_cast<std::size_t>(*std::max_element(ns.begin(), ns.end())));
  const std::vector<ScalePoint> points = scale_points(o, ns, transports, levels, discs);
  std::vector<Outcome> done;  // done[i]: the outcome of points[i]
  const json none;
  std::size_t row = 0;  // the Kairos point the next run belongs to
  int rc = 0;
  for (std::size_t i = 0; i < points.size() && !g_stop.load(); ++i) {
    const ScalePoint& p = points[i];
    if (p.run == Run::Kairos) row = i;
    Outcome r = run_scale_point(o, bin, p, pki, i == row ? none : done[row].j, i > 0 ? done[i - 1].j : none);
    if ((p.run == Run::Kairos || p.run == Run::Record) && !r.j["success"].get<bool>()) rc = 1;
    done.push_back(std::move(r));
    std::ofstream(o.out + "/scale.json") << scale_rows(points, done).dump(2) << '\n';
    if (p.run == Run::Kairos && done.back().timed_out) {
      std::fprintf(stderr, "kairos-bench scale: N=%d (security %s) took more than %.0f s: stopping here\n", p.n,
                   p.security.c_str(), o.point_timeout_s);
      break;
    }
  }
  for (const json& r : scale_rows(points, done)) {
    const std::vector<double> ratios = r.value("record_rtf_ratios", std::vector<double>{});
    if (ratios.size() > 1)
      std::fprintf(stderr, "  N=%d --record: median ratio %.2f of %zu pairs (min %.2f, max %.2f)\n", r["agents"].get<int>(),
                   number(r, "record_rtf_ratio"), ratios.size(), ratios.front(), ratios.back());
    if (r.contains("rtf_ratio_over_off"))
      std::fprintf(stderr, "  N=%d %s: rtf / plain rtf %.2f\n", r["agents"].get<int>(), r["security"].get<std::string>().c_str(),
                   number(r, "rtf_ratio_over_off"));
  }
  plot("scale", o.out);
  std::printf("%s/scale.json\n", o.out.c_str());
  return g_stop.load() ? 130 : rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kairos-bench: latency and scale benchmarks of the kairos processes over DDS", "kairos-bench"};
  app.require_subcommand(1);
  LatencyOptions lo;
  lo.scenario = default_scenario();
  CLI::App* lat = app.add_subcommand("latency", "closed-loop sim<->agent round trip vs a raw vendor-API ping-pong");
  lat->add_option("--dds", lo.dds, "cyclone or fastdds (default cyclone)")->check(CLI::IsMember({"cyclone", "fastdds"}));
  lat->add_option("--samples", lo.samples, "samples per side, split over the rounds (default 5000)")->check(CLI::PositiveNumber);
  lat->add_option("--rounds", lo.rounds, "interleaved rounds kairos/raw (default 5)")->check(CLI::Range(1, 1000));
  lat->add_option("--warmup", lo.warmup, "samples dropped at the start of every run (default 200)")->check(CLI::NonNegativeNumber);
  lat->add_option("--out", lo.out, "output directory (default bench-out/latency-<dds>)");
  lat->add_option("--scenario", lo.scenario, "scenario the sim and agent run (default scenarios/catch.yaml, shortened)");
  lat->add_option("--ddsperf-s", lo.ddsperf_s, "ddsperf run length [s] (default 5)")->check(CLI::PositiveNumber);
  lat->add_option("--timeout-s", lo.timeout_s, "bound on each run [s] (default 120)")->check(CLI::PositiveNumber);
  ScaleOptions so;
  so.scenario = default_scenario();
  CLI::App* sc = app.add_subcommand("scale", "kairos run catch.yaml for N agents: real-time factor, lateness, RSS, discovery");
  sc->add_option("--dds", so.dds, "cyclone or fastdds (default cyclone)")->check(CLI::IsMember({"cyclone", "fastdds"}));
  sc->add_option("--agents", so.agents, "comma-separated agent counts (default 1,2,4,8,16,32,64)");
  sc->add_option("--mode", so.mode, "lockstep (default) or realtime")->check(CLI::IsMember({"lockstep", "realtime"}));
  sc->add_option("--rate", so.rate, "realtime: sim seconds per wall second (default 1 = 1 kHz at dt 1 ms)")
      ->check(CLI::PositiveNumber);
  sc->add_option("--out", so.out, "output directory (default bench-out/scale-<dds>-<mode>)");
  sc->add_option("--scenario", so.scenario, "scenario (default scenarios/catch.yaml)");
  sc->add_flag("--record", so.record, "after each N also run it with --record: real-time factor with and without, MB per vehicle-second");
  sc->add_option("--discovery", so.discovery,
                 "comma-separated kairos run --discovery modes (auto, multicast, peers), each N run at every one, interleaved "
                 "(default: kairos run's default)");
  sc->add_option("--record-pairs", so.record_pairs, "--record: this many (record, plain) pairs per N, alternating; record_rtf_ratio is the median of the pairs' ratios (default 1)")
      ->check(CLI::Range(1, 50));
  sc->add_option("--transport", so.transport,
                 "comma-separated same-host data paths, udp and/or shm (node --transport; default udp): each N, and "
                 "its --raw baseline, at every one");
  sc->add_flag("--raw", so.raw, "after each N also run the bare prototype in the same mode (vendor API, N pong processes)");
  sc->add_option("--point-timeout-s", so.point_timeout_s, "stop at the first N whose run exceeds this [s] (default 900: Fast DDS needs ~330 s for N = 64 on 2 cores)")
      ->check(CLI::PositiveNumber);
  kb::NetworkOptions no;
  CLI::App* net = app.add_subcommand(
      "network", "realtime catch over network namespaces under one-way delay x loss on the sim's link (root)");
  net->add_option("--dds", no.dds, "comma-separated vendor specs: cyclone, fastdds, mixed (default cyclone,fastdds)");
  net->add_option("--delays-ms", no.delays_ms, "one-way delays [ms] (default 0,1,2,5,10,20,50)");
  net->add_option("--loss-pct", no.loss_pct, "loss in each direction [%] (default 0,1,5)");
  net->add_option("--refine", no.refine, "bisection points locating the tolerated delay, per vendor and loss (default 2)")
      ->check(CLI::Range(0, 10));
  net->add_option("--tolerance-m", no.tolerance_m, "e(t_b) bound defining the tolerated delay [m] (default 0.01)")
      ->check(CLI::PositiveNumber);
  net->add_option("--scenario", no.scenario, "scenario (default scenarios/catch.yaml)");
  net->add_option("--out", no.out, "output directory (default bench-out/network)");
  net->add_option("--point-timeout-s", no.point_timeout_s, "bound on each point [s] (default scenario duration + 90)")
      ->check(CLI::PositiveNumber);
  net->add_option("--seed", no.seed, "relay loss seed base (default 1)");
  net->add_option("--jitter-ms", no.jitter_ms, "uniform +- jitter around each delay, each direction [ms] (default 0)");
  net->add_option("--controller", no.controller, "smc_tbg or lee: the agents' controller (default: the scenario's controller.type)");
  net->add_option("--playout", no.playout,
                  "playout delay of each point: auto (2 (delay + jitter) + 3 ms, in steps), none, or N steps "
                  "(default auto)");
  const std::string security_help =
      "DDS Security of the kairos processes: off, sign, encrypt, or a comma-separated list of them run interleaved "
      "(default off). Each protected level makes its PKI with `kairos security init --protection L` in OUT/pki-L; "
      "the bare vendor side always runs plain; one vendor per run (secure mixed vendors do not handshake)";
  lat->add_option("--security", lo.security, security_help);
  sc->add_option("--security", so.security, security_help);
  for (CLI::App* sub : {lat, sc}) {
    sub->add_option("--domain-base", g_domains.base, "first DDS domain id of the runs (default 200)")->check(CLI::Range(1, 232));
    sub->add_option("--domain-count", g_domains.count, "DDS domain ids from --domain-base the runs cycle through (default 33)")
        ->check(CLI::Range(1, 232));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 3;
  }
  if (g_domains.base + g_domains.count - 1 > 232) {
    std::fprintf(stderr, "kairos-bench: --domain-base %d --domain-count %d reaches past domain id 232; give a smaller range\n",
                 g_domains.base, g_domains.count);
    return 3;
  }
  for (const auto& [sub, list] : {std::pair{lat, &lo.security}, std::pair{sc, &so.security}}) {
    if (!sub->parsed()) continue;
    try {
      if (any_secure(parse_security(*list)) && g_domains.base > kairos::security::kMaxSecureDomainId) {
        std::fprintf(stderr, "kairos-bench: --security %s needs domain ids <= %d (DDS Security); give a lower --domain-base\n",
                     list->c_str(), kairos::security::kMaxSecureDomainId);
        return 3;
      }
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "kairos-bench: %s\n", e.what());
      return 3;
    }
  }
  struct sigaction sa{};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
  try {
    if (lat->parsed()) return cmd_latency(lo);
    if (net->parsed()) return kb::cmd_network(no, g_stop);
    return cmd_scale(so);
  } catch (const kairos::security::ConfigError& e) {
    std::fprintf(stderr, "kairos-bench: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-bench: error: %s\n", e.what());
    return 2;
  }
}
