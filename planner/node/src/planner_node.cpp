#include "planner_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <nlohmann/json.hpp>
#include <vector>

#include "kairos/dds/topics.hpp"
#include "kairos/node/common.hpp"
#include "kairos/plan/catch_replanner.hpp"
#include "kairos/wire/wire.hpp"
#include "fix_queue.hpp"

namespace kairos::planner_node {

namespace msg = dds::msg;
using namespace std::chrono_literals;

namespace {

struct Arrival {
  bool seen = false;
  std::uint64_t step = 0;  // step of the sample used
  double error_m = std::numeric_limits<double>::infinity();
  bool alive = true;
};

void write_json(const std::string& path, const nlohmann::json& j) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw std::runtime_error("cannot write " + path + " (check that the run directory is writable)");
    f << j.dump(2) << '\n';
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot move " + tmp + " to " + path);
}

// The running catch (scenario replans()): the same CatchReplanner as the
// in-process run, fed the sim's target fixes and the swarm's alive flags;
// each revision goes out on kairos/plan. A revision is made from the swarm
// sample of the step it is due at (in lockstep the sim sends that sample and
// holds the step until the revision is back), from the fixes up to that step.
class Replanning {
 public:
  Replanning(const scenario::Core& s, std::size_t n, dds::Participant& p, const std::string& out_dir)
      : s_(s),
        n_(n),
        domain_(p.domain_id()),
        rp_(scenario::replanner_config(s), n),
        fixes_(s.fix_every_steps(), scenario::last_step(s)),
        fix_every_(s.fix_every_steps()),
        positions_(n, Eigen::Vector3d::Zero()),
        alive_(n, 1) {
    if (s.target.moving()) target_r_ = dds::topics::kTarget.reader(p);
    target_csv_ = std::fopen((out_dir + "/target.csv").c_str(), "w");
    revisions_csv_ = std::fopen((out_dir + "/revisions.csv").c_str(), "w");
    if (!target_csv_ || !revisions_csv_) throw std::runtime_error("cannot write target.csv / revisions.csv in " + out_dir);
    std::fputs("step,t_s,fix_x,fix_y,fix_z,est_x,est_y,est_z\n", target_csv_);
    std::fputs("step,t_s,plan_id,vehicle,contact_x,contact_y,contact_z,target_x,target_y,target_z,late,compute_s\n",
               revisions_csv_);
  }
  ~Replanning() {
    std::fclose(target_csv_);
    std::fclose(revisions_csv_);
  }
  Replanning(const Replanning&) = delete;
  Replanning& operator=(const Replanning&) = delete;

  void initial(const plan::PlanResult& plans) {
    contacts_.resize(n_);
    for (const plan::VehiclePlan& vp : plans.vehicles) {
      contacts_[vp.vehicle_id] = vp.contact_w;
      row(0, 0.0, vp, s_.catch_mission.target_w, false, 0.0);
    }
  }
  /// One swarm sample (chunks of a step are gathered; a step is handled once, in order).
  /// False: the fixes up to a due step did not arrive in time (the sim is gone).
  bool on_swarm(const msg::SwarmState& sw, double fix_timeout_s, dds::Writer<msg::Plan>& plan_w) {
    if (sw.step <= done_step_ && have_any_) return true;
    if (!gathering_ || sw.step != gather_step_) {
      gathering_ = true;
      gather_step_ = sw.step;
      gathered_ = 0;
    }
    for (std::size_t j = 0, count = wire::swarm_count(sw); j < count; ++j) {
      const msg::SwarmVehicle& v = sw.vehicles[j];
      if (v.id >= n_) continue;
      positions_[v.id] = Eigen::Vector3d(v.p_w[0], v.p_w[1], v.p_w[2]);
      alive_[v.id] = v.alive;
    }
    if (++gathered_ < wire::swarm_chunks(n_)) return true;
    gathering_ = false;
    const std::uint64_t k = sw.step;
    const std::uint64_t from = have_any_ ? done_step_ + 1 : 1;
    have_any_ = true;
    done_step_ = k;
    for (std::uint32_t id = 0; id < n_; ++id)
      if (rp_.present(id) && !alive_[id]) {
        rp_.remove(id);
        std::fprintf(stderr, "kairos-planner: vehicle %u gone at t = %.3f s (step %llu): re-planning for the others\n", id,
                     static_cast<double>(k) * s_.dt_s, static_cast<unsigned long long>(k));
      }
    bool due = false;
    for (std::uint64_t j = from; j <= k && !due; ++j) due = rp_.due(j);
    if (!fold_fixes(k, due, fix_timeout_s)) return false;
    if (!due) return true;
    const auto t0 = std::chrono::steady_clock::now();
    plan::Revision rev;
    try {
      rev = rp_.replan(k, positions_);
    } catch (const std::invalid_argument&) {
      return true;  // no vehicle left
    }
    wire::PlanHeader h;
    h.n_vehicles = static_cast<std::uint32_t>(n_);
    h.target_w = rev.target_w;
    for (const plan::VehiclePlan& vp : rev.plans) plan_w.write(wire::to_msg(vp, h));
    const double compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    compute_max_s_ = std::max(compute_max_s_, compute_s);
    ++revisions_;
    for (const plan::VehiclePlan& vp : rev.plans) {
      contacts_[vp.vehicle_id] = vp.contact_w;
      const bool late = std::find(rev.late_ids.begin(), rev.late_ids.end(), vp.vehicle_id) != rev.late_ids.end();
      row(k, static_cast<double>(k) * s_.dt_s, vp, rev.target_w, late, compute_s);
    }
    for (std::uint32_t id : rev.late_ids)
      std::fprintf(stderr, "kairos-planner: plan %u: vehicle %u cannot reach its contact point by t_b; it meets later\n",
                   rev.plan_id, id);
    if (!rev.separation_ok)
      std::fprintf(stderr, "kairos-planner: plan %u: planned separation %.3f m below the safety distance\n", rev.plan_id,
                   rev.planned_min_separation_m);
    return true;
  }

  const Eigen::Vector3d& contact(std::size_t id) const { return contacts_[id]; }
  bool present(std::uint32_t id) const { return rp_.present(id); }
  std::uint32_t revisions() const { return revisions_; }
  std::uint64_t refused_fixes() const { return fixes_.refused(); }
  double compute_max_s() const { return compute_max_s_; }

 private:
  // Folds every fix of a step <= k into the estimate, in order (as in
  // process: the fix of step k before the revision of step k). `need`: a
  // revision is due at k, so the newest fix step <= k must be in first.
  bool fold_fixes(std::uint64_t k, bool need, double timeout_s) {
    if (!target_r_) return true;
    const std::uint64_t last_fix = k / fix_every_ * fix_every_;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      while (auto f = target_r_.take_one()) {
        const std::string why = fixes_.offer(*f);
        if (!why.empty() && fixes_.refused() == 1)
          std::fprintf(stderr,
                       "kairos-planner: ignored a target fix: %s (another writer on domain %d? only the first is "
                       "named; counted in planner.json refused_fixes)\n",
                       why.c_str(), domain_);
      }
      while (const auto f = fixes_.pop_through(k)) {
        const double t = static_cast<double>(f->step) * s_.dt_s;
        rp_.on_fix(t, f->p_w);
        const Eigen::Vector3d e = rp_.estimator().position_at(t);
        std::fprintf(target_csv_, "%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", static_cast<unsigned long long>(f->step), t,
                     f->p_w.x(), f->p_w.y(), f->p_w.z(), e.x(), e.y(), e.z());
      }
      if (!need || fixes_.popped_through() >= static_cast<std::int64_t>(last_fix)) return true;
      if (std::chrono::steady_clock::now() >= deadline) {
        std::fprintf(stderr,
                     "kairos-planner: the target fix of step %llu did not arrive within %.0f s (is kairos-sim running?)\n",
                     static_cast<unsigned long long>(last_fix), timeout_s);
        return false;
      }
      target_r_.wait_for_data(10ms);
    }
  }
  void row(std::uint64_t k, double t, const plan::VehiclePlan& vp, const Eigen::Vector3d& target, bool late, double compute_s) {
    std::fprintf(revisions_csv_, "%llu,%.9g,%u,%u,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.6f\n", static_cast<unsigned long long>(k), t,
                 vp.plan_id, vp.vehicle_id, vp.contact_w.x(), vp.contact_w.y(), vp.contact_w.z(), target.x(), target.y(),
                 target.z(), late ? 1 : 0, compute_s);
  }

  const scenario::Core& s_;
  std::size_t n_;
  int domain_;
  plan::CatchReplanner rp_;
  dds::Reader<msg::TargetFix> target_r_;
  FixQueue fixes_;
  std::uint64_t fix_every_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<std::uint8_t> alive_;
  std::vector<Eigen::Vector3d> contacts_;
  bool have_any_ = false, gathering_ = false;
  std::uint64_t done_step_ = 0, gather_step_ = 0;
  std::size_t gathered_ = 0;
  std::uint32_t revisions_ = 0;
  double compute_max_s_ = 0.0;
  std::FILE* target_csv_ = nullptr;
  std::FILE* revisions_csv_ = nullptr;
};

}  // namespace

int run(const PlannerOptions& o, const std::atomic<bool>& stop) {
  const scenario::Core& s = o.scenario;
  const std::size_t n = o.agents;
  const std::size_t chunks = wire::swarm_chunks(n);
  const std::uint64_t steps = scenario::last_step(s);

  dds::ParticipantOptions po;
  po.name = "kairos-planner";
  po.security = o.security;
  auto p = dds::make_participant(o.vendor, o.domain, po);
  auto swarm_r = dds::topics::kSwarm.reader(*p);
  auto plan_w = dds::topics::kPlan.writer(*p);
  // Before the first plan: the sim starts once it holds the plans, and its
  // first target fix must find this reader.
  std::optional<Replanning> replanning;
  if (s.replans()) replanning.emplace(s, n, *p, o.out_dir);

  // 1. The true initial states: every chunk of step 0.
  std::vector<core::VehicleState> initial(n);
  std::vector<char> have_chunk(chunks, 0);
  std::size_t have = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration<double>(o.start_timeout_s);
  while (have < chunks) {
    if (stop.load()) return node::kExitInterrupted;
    if (std::chrono::steady_clock::now() >= deadline) {
      std::fprintf(stderr,
                   "kairos-planner: no initial swarm state from kairos-sim within %.0f s on domain %d (%zu of %zu chunk(s)); "
                   "is kairos-sim running with --agents %zu?\n",
                   o.start_timeout_s, o.domain, have, chunks, n);
      return node::kExitMiddleware;
    }
    swarm_r.wait_for_data(50ms);
    while (auto sw = swarm_r.take_one()) {
      if (sw->step != 0) continue;
      if (sw->n_total != n) {
        std::fprintf(stderr, "kairos-planner: the sim flies %u vehicles but this planner was started with --agents %zu\n",
                     sw->n_total, n);
        return node::kExitUsage;
      }
      if (sw->chunk >= chunks || have_chunk[sw->chunk]) continue;
      for (std::size_t j = 0, count = wire::swarm_count(*sw); j < count; ++j) {
        const msg::SwarmVehicle& v = sw->vehicles[j];
        if (v.id < n) initial[v.id] = wire::from_swarm_vehicle(v);
      }
      have_chunk[sw->chunk] = 1;
      ++have;
    }
  }

  // 2. The plans, exactly as in process, one Plan instance per vehicle.
  const plan::PlanResult plans = scenario::make_plans(s, initial);
  wire::PlanHeader h;
  h.n_vehicles = static_cast<std::uint32_t>(n);
  for (const auto& vp : plans.vehicles) {
    h.target_w = s.mission == scenario::MissionType::kCatch ? s.catch_mission.target_w : vp.contact_w;
    plan_w.write(wire::to_msg(vp, h));
  }
  const double plan_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "kairos-planner: %zu plan(s) published %.2f s after start (ring radius %.3f m)%s\n", n, plan_s,
               plans.ring_radius_m, replanning ? "; re-planning" : "");
  if (replanning) replanning->initial(plans);

  // 3. Watch the swarm: arrival error at t_b from the sample of the t_b step (or the nearest one).
  const double t_b = plans.vehicles.front().phases.empty() ? 0.0 : plans.vehicles.front().phases.front().t_tbg_end_s;
  const std::uint64_t k_tb = scenario::step_at(s, t_b);
  std::vector<Arrival> arr(n);
  std::string end_reason = "completed";
  auto last_sample = std::chrono::steady_clock::now();
  bool ended = false;
  std::uint64_t last_step_seen = 0;
  // Ended once every vehicle was seen at the last step: sharded sims
  // (kairos-sim --shard) each send their own vehicles and finish apart.
  std::vector<char> at_end(n, 0);
  std::size_t at_end_count = 0;
  while (!ended) {
    if (stop.load()) {
      end_reason = "interrupted";
      break;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_sample > std::chrono::duration<double>(o.idle_timeout_s)) {
      end_reason = "sim gone (no swarm state for " + std::to_string(static_cast<int>(o.idle_timeout_s)) + " s)";
      break;
    }
    if (!swarm_r.wait_for_data(50ms)) continue;
    while (auto sw = swarm_r.take_one()) {
      last_sample = std::chrono::steady_clock::now();
      last_step_seen = std::max(last_step_seen, sw->step);
      if (replanning && !replanning->on_swarm(*sw, o.idle_timeout_s, plan_w)) {
        end_reason = "sim gone (no target fix)";
        ended = true;
        break;
      }
      for (std::size_t j = 0, count = wire::swarm_count(*sw); j < count; ++j) {
        const msg::SwarmVehicle& v = sw->vehicles[j];
        if (v.id >= n) continue;
        if (sw->step >= steps && !at_end[v.id]) {
          at_end[v.id] = 1;
          ++at_end_count;
        }
        Arrival& a = arr[v.id];
        const auto dist = [&](std::uint64_t st) { return st > k_tb ? st - k_tb : k_tb - st; };
        if (!a.seen || dist(sw->step) < dist(a.step)) {
          a.seen = true;
          a.step = sw->step;
          a.alive = v.alive != 0;
          const Eigen::Vector3d pos(v.p_w[0], v.p_w[1], v.p_w[2]);
          a.error_m = (pos - (replanning ? replanning->contact(v.id) : plans.vehicles[v.id].contact_w)).norm();
        }
      }
      if (at_end_count == n) ended = true;
    }
  }

  // 4. Report.
  const double limit = s.success.arrival_error_max_m;
  bool ok = true;
  nlohmann::json j;
  j["scenario"] = s.name;
  j["agents"] = n;
  j["dds"] = dds::to_string(o.vendor);
  j["t_b_s"] = t_b;
  j["t_b_step"] = k_tb;
  j["arrival_error_max_m"] = std::isfinite(limit) ? nlohmann::json(limit) : nlohmann::json(nullptr);
  j["plan_published_after_s"] = plan_s;
  j["ring_radius_m"] = plans.ring_radius_m;
  j["last_step_seen"] = last_step_seen;
  j["end_reason"] = end_reason;
  if (replanning) {
    j["plan_revisions"] = replanning->revisions();
    j["revision_compute_max_s"] = replanning->compute_max_s();
    j["refused_fixes"] = replanning->refused_fixes();
  }
  nlohmann::json vs = nlohmann::json::array();
  std::printf("kairos-planner: arrival at t_b = %.3f s (step %llu), %s\n", t_b, static_cast<unsigned long long>(k_tb),
              end_reason.c_str());
  for (std::size_t i = 0; i < n; ++i) {
    const Arrival& a = arr[i];
    const bool exact = a.seen && a.step == k_tb;
    const bool removed = replanning && !replanning->present(static_cast<std::uint32_t>(i));  // lost: not judged
    const bool pass = removed || (a.seen && a.error_m <= limit);
    ok = ok && pass;
    nlohmann::json v;
    v["id"] = i;
    v["arrival_error_m"] = a.seen ? nlohmann::json(a.error_m) : nlohmann::json(nullptr);
    v["sample_step"] = a.seen ? nlohmann::json(a.step) : nlohmann::json(nullptr);
    v["sample"] = !a.seen ? "none" : exact ? "t_b step" : "nearest step (t_b sample lost)";
    v["alive"] = a.alive;
    v["removed"] = removed;
    v["ok"] = pass;
    vs.push_back(v);
    if (n <= 10 || i < 8) {
      if (removed)
        std::printf("  vehicle %zu: out of the team (not judged)\n", i);
      else if (a.seen)
        std::printf("  vehicle %zu: e(t_b) = %.3f mm (%s%s)%s\n", i, a.error_m * 1e3,
                    exact ? "sample of the t_b step" : "nearest sample, step ", exact ? "" : std::to_string(a.step).c_str(),
                    pass ? "" : "  ABOVE LIMIT");
      else
        std::printf("  vehicle %zu: no swarm sample\n", i);
    }
  }
  j["vehicles"] = vs;
  j["success"] = ok;
  try {
    write_json(o.out_dir + "/planner.json", j);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kairos-planner: %s\n", e.what());
  }
  std::fflush(stdout);
  plan_w.wait_for_acks(200ms);
  if (end_reason == "interrupted") return node::kExitInterrupted;
  return ok ? node::kExitOk : node::kExitCriteria;
}

}  // namespace kairos::planner_node
