#include "shards.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "kairos/node/exit_codes.hpp"
#include "kairos/record/recorder.hpp"

namespace kairos::launch {

namespace {

using nlohmann::json;

struct Shard {
  std::string dir;
  json metrics;
  std::vector<std::uint32_t> ids;  // its vehicles, in the order of its positions.bin
  std::uint64_t steps = 0;
};

bool read_json(const std::string& path, json& out) {
  std::ifstream f(path);
  if (!f) return false;
  out = json::parse(f, nullptr, false);
  return out.is_object();
}

bool write_atomically(const std::string& path, const std::string& bytes) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()))) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

// A trajectory.csv row's sort key: (step, id), the first and third fields.
struct Key {
  std::uint64_t step = 0, id = 0;
  bool operator<(const Key& o) const { return step != o.step ? step < o.step : id < o.id; }
};
bool row_key(const std::string& line, Key& k) {
  const auto c1 = line.find(',');
  const auto c2 = c1 == std::string::npos ? c1 : line.find(',', c1 + 1);
  const auto c3 = c2 == std::string::npos ? c2 : line.find(',', c2 + 1);
  if (c3 == std::string::npos) return false;
  try {
    k.step = std::stoull(line.substr(0, c1));
    k.id = std::stoull(line.substr(c2 + 1, c3 - c2 - 1));
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

std::string merge_csv(const std::vector<Shard>& shards, std::string& out) {
  struct Stream {
    std::ifstream f;
    std::string line;
    Key key;
    bool more = false;
  };
  std::vector<Stream> st(shards.size());
  std::string header;
  for (std::size_t s = 0; s < shards.size(); ++s) {
    const std::string path = shards[s].dir + "/trajectory.csv";
    st[s].f.open(path, std::ios::binary);
    std::string h;
    if (!st[s].f || !std::getline(st[s].f, h)) return "cannot read " + path;
    if (s == 0) header = h;
    if (h != header) return path + " has another header than shard 0's (shards of different builds?)";
  }
  auto advance = [&](std::size_t s) -> std::string {
    Stream& x = st[s];
    x.more = static_cast<bool>(std::getline(x.f, x.line)) && !x.line.empty();
    if (x.more && !row_key(x.line, x.key)) return shards[s].dir + "/trajectory.csv: a row without step and id";
    return "";
  };
  for (std::size_t s = 0; s < st.size(); ++s)
    if (std::string e = advance(s); !e.empty()) return e;
  out = header + '\n';
  for (;;) {  // M-way merge; each shard's rows are in (step, id) order already
    std::size_t best = st.size();
    for (std::size_t s = 0; s < st.size(); ++s)
      if (st[s].more && (best == st.size() || st[s].key < st[best].key)) best = s;
    if (best == st.size()) break;
    out += st[best].line;
    out += '\n';
    if (std::string e = advance(best); !e.empty()) return e;
  }
  return "";
}

// The swarm's min separation over every step that every shard flew, from the
// true positions: the Recorder's rule (record::min_pairwise_distance) on the
// whole swarm, step by step.
std::string min_separation(const std::vector<Shard>& shards, std::size_t n, double dt_s, double& min_m, double& at_s) {
  std::vector<std::ifstream> f(shards.size());
  std::uint64_t steps = std::numeric_limits<std::uint64_t>::max();
  for (std::size_t s = 0; s < shards.size(); ++s) {
    const std::string path = shards[s].dir + "/" + shards[s].metrics["shard"].value("positions", std::string());
    f[s].open(path, std::ios::binary | std::ios::ate);
    if (!f[s]) return "cannot read " + path;
    const auto bytes = static_cast<std::uint64_t>(f[s].tellg());
    if (bytes != shards[s].steps * shards[s].ids.size() * 3 * sizeof(double))
      return path + " does not hold " + std::to_string(shards[s].steps) + " steps of " + std::to_string(shards[s].ids.size()) +
             " vehicle(s) (a shard killed mid-write?)";
    f[s].seekg(0);
    steps = std::min(steps, shards[s].steps);
  }
  min_m = record::kUnlimited;
  at_s = 0.0;
  std::vector<Eigen::Vector3d> p(n, Eigen::Vector3d::Zero());
  std::vector<std::pair<double, std::size_t>> scratch;
  std::vector<double> block;
  for (std::uint64_t k = 0; k < steps; ++k) {
    for (std::size_t s = 0; s < shards.size(); ++s) {
      block.resize(shards[s].ids.size() * 3);
      f[s].read(reinterpret_cast<char*>(block.data()), static_cast<std::streamsize>(block.size() * sizeof(double)));
      for (std::size_t i = 0; i < shards[s].ids.size(); ++i)
        p[shards[s].ids[i]] = Eigen::Vector3d(block[3 * i], block[3 * i + 1], block[3 * i + 2]);
    }
    if (n < 2) continue;
    const double best = record::min_pairwise_distance(p, min_m, scratch);
    if (best < min_m) {
      min_m = best;
      at_s = static_cast<double>(k) * dt_s;
    }
  }
  return "";
}

double max_of(const std::vector<Shard>& shards, const char* key) {
  double v = 0.0;
  for (const Shard& s : shards)
    if (s.metrics.contains(key) && s.metrics[key].is_number()) v = std::max(v, s.metrics[key].get<double>());
  return v;
}

}  // namespace

std::string shard_dir(const std::string& run_dir, std::size_t s) { return run_dir + "/shards/" + std::to_string(s); }

MergeResult merge_shards(const std::string& run_dir) {
  MergeResult r;
  std::vector<Shard> shards(1);
  shards[0].dir = shard_dir(run_dir, 0);
  if (!read_json(shards[0].dir + "/metrics.json", shards[0].metrics) || !shards[0].metrics.contains("shard")) {
    r.error = "no sharded sim's metrics.json in " + shards[0].dir + " (was the run flown with --sims M?)";
    return r;
  }
  const std::size_t m = shards[0].metrics["shard"].value("count", std::size_t{0});
  const std::size_t n = shards[0].metrics.value("agents", std::size_t{0});
  if (m < 2 || n < m) {
    r.error = shards[0].dir + "/metrics.json: shard count " + std::to_string(m) + " for " + std::to_string(n) + " vehicles";
    return r;
  }
  shards.resize(m);
  std::vector<char> have(n, 0);
  for (std::size_t s = 0; s < m; ++s) {
    Shard& sh = shards[s];
    sh.dir = shard_dir(run_dir, s);
    if (s > 0 && !read_json(sh.dir + "/metrics.json", sh.metrics)) {
      r.error = "no metrics.json of shard " + std::to_string(s) + " in " + sh.dir + " (every shard 0-" + std::to_string(m - 1) +
                " must have flown; after a multi-host run copy each host's shards/S here)";
      return r;
    }
    const json& info = sh.metrics.value("shard", json::object());
    if (info.value("index", m) != s || info.value("count", std::size_t{0}) != m || sh.metrics.value("agents", std::size_t{0}) != n ||
        sh.metrics.value("seed", 0ull) != shards[0].metrics.value("seed", 0ull) ||
        sh.metrics.value("scenario", std::string()) != shards[0].metrics.value("scenario", std::string())) {
      r.error = sh.dir + "/metrics.json is not shard " + std::to_string(s) + "/" + std::to_string(m) + " of the run in " +
                shards[0].dir + " (other scenario, seed, N or shard count)";
      return r;
    }
    sh.steps = sh.metrics.value("steps", std::uint64_t{0});
    for (const json& v : sh.metrics["vehicles"]) {
      const std::size_t id = v.value("id", n);
      if (id >= n || have[id]) {
        r.error = sh.dir + "/metrics.json: vehicle " + std::to_string(id) + " out of range or in two shards";
        return r;
      }
      have[id] = 1;
      sh.ids.push_back(static_cast<std::uint32_t>(id));
    }
  }
  if (std::count(have.begin(), have.end(), 1) != static_cast<std::ptrdiff_t>(n)) {
    r.error = "the shards under " + run_dir + "/shards fly " + std::to_string(std::count(have.begin(), have.end(), 1)) + " of " +
              std::to_string(n) + " vehicles";
    return r;
  }

  std::string csv;
  if (std::string e = merge_csv(shards, csv); !e.empty()) {
    r.error = e;
    return r;
  }
  const json& info0 = shards[0].metrics["shard"];
  double min_m = 0.0, at_s = 0.0;
  if (std::string e = min_separation(shards, n, info0.value("dt_s", 0.0), min_m, at_s); !e.empty()) {
    r.error = e;
    return r;
  }

  json out = shards[0].metrics;
  out.erase("shard");
  json vehicles = json::array();
  bool interrupted = false;
  long failing = -1;
  std::string failure;
  for (const Shard& sh : shards) {
    for (const json& v : sh.metrics["vehicles"]) {
      vehicles.push_back(v);
      r.any_lost = r.any_lost || v.value("lost", false);
    }
    interrupted = interrupted || sh.metrics.value("exit_reason", std::string()) != "completed";
    const json& fv = sh.metrics["shard"]["failure_vehicle"];
    if (fv.is_number() && (failing < 0 || fv.get<long>() < failing)) {
      failing = fv.get<long>();
      failure = sh.metrics.value("failure", std::string());
    }
  }
  std::sort(vehicles.begin(), vehicles.end(), [](const json& a, const json& b) { return a["id"] < b["id"]; });
  out["vehicles"] = vehicles;
  out["min_separation_m"] = std::isfinite(min_m) ? json(min_m) : json(nullptr);
  out["min_separation_t_s"] = at_s;
  for (const Shard& sh : shards)  // an interrupted run: as far as every shard flew
    if (sh.steps < out.value("steps", std::uint64_t{0})) {
      out["steps"] = sh.metrics["steps"];
      out["sim_s"] = sh.metrics["sim_s"];
    }
  if (interrupted) {
    out["exit_reason"] = "interrupted";
    out["success"] = false;
    out["failure"] = "interrupted before the end";
  } else if (failing >= 0) {
    out["success"] = false;
    out["failure"] = failure;
  } else {
    std::string why;
    const bool ok = record::meets_separation(n, min_m, info0.value("separation_criterion_m", 0.0), &why);
    out["success"] = ok;
    out["failure"] = why;
  }
  r.success = out["success"].get<bool>();
  const double wall = max_of(shards, "wall_s");
  out["wall_s"] = wall;
  out["realtime_factor"] = wall > 0 ? out["sim_s"].get<double>() / wall : 0.0;
  for (const char* k : {"time_to_start_s", "command_rtt_p50_us", "command_rtt_p99_us", "command_rtt_max_us", "realtime_overruns",
                        "realtime_slip_s", "command_age_p50_steps", "command_age_p99_steps", "command_age_max_steps"})
    if (out.contains(k)) out[k] = out[k].is_number_unsigned() ? json(static_cast<std::uint64_t>(max_of(shards, k))) : json(max_of(shards, k));
  if (out.contains("command_age_histogram")) {
    std::map<std::size_t, std::uint64_t> h;
    for (const Shard& sh : shards)
      for (const auto& [age, count] : sh.metrics.value("command_age_histogram", json::object()).items())
        h[std::stoul(age)] += count.get<std::uint64_t>();
    json hj = json::object();
    for (const auto& [age, count] : h) hj[std::to_string(age)] = count;
    out["command_age_histogram"] = hj;
  }
  if (!write_atomically(run_dir + "/trajectory.csv", csv) || !write_atomically(run_dir + "/metrics.json", out.dump(2) + "\n")) {
    r.error = "cannot write the merged trajectory.csv / metrics.json in " + run_dir + " (check that it is writable)";
    return r;
  }
  return r;
}

int merge_shards_main(int argc, char** argv) {
  if (argc != 2 || std::string(argv[1]).rfind("-", 0) == 0) {
    std::fprintf(stderr, "usage: kairos merge-shards RUN_DIR (RUN_DIR/shards/0..M-1 from kairos run --sims M [--only sim=S])\n");
    return argc == 2 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") ? node::kExitOk : node::kExitUsage;
  }
  const MergeResult r = merge_shards(argv[1]);
  if (!r.error.empty()) {
    std::fprintf(stderr, "kairos: merge-shards: %s\n", r.error.c_str());
    return node::kExitUsage;
  }
  std::printf("kairos: merged the shards of %s into its trajectory.csv and metrics.json: %s\n", argv[1],
              r.success ? "success" : "criteria FAILED");
  return r.success && !r.any_lost ? node::kExitOk : node::kExitCriteria;
}

}  // namespace kairos::launch
