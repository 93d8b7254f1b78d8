#include "sim_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <thread>

#include "kairos/node/common.hpp"
#include "kairos/wire/wire.hpp"
#include "ack_pacer.hpp"

namespace kairos::sim_node {

using namespace std::chrono_literals;

namespace {
// Before blaming the silent agents for a liveliness loss, they must stay
// silent this long (and the alive count must still be short). On a starved
// host a live agent's 400 ms lease can lapse and come back. In real time
// 300 ms of silence on top keeps such an agent flying while a dead one is
// still named within ~0.7 s of its death (lease + grace). In lockstep the sim
// waits for the answer anyway, so naming a death later costs only wall time,
// never a step: half the step timeout (1 s by default; a silent agent whose
// lease holds is named hung at the full timeout) keeps agents starved for
// longer (seen at load 27 on 2 cores: both agents' leases lapsed at once).
constexpr std::int64_t kDeathGraceNs = 300'000'000;
constexpr std::int64_t kResendNs = 100'000'000;  // lockstep: re-send an unanswered state after this
constexpr std::int64_t kMaxWaitNs = 20'000'000;  // every wait re-checks stop and the losses this often
// Playout, real time: a held command older than its playout step by more than
// this gives thrust only (collect_playout_locked). Loaded-host runs at rate 2
// see ages beyond the playout of at most 13-31 steps, outages 100+ steps.
constexpr std::uint64_t kStaleTorqueSteps = 32;

loss::LossPolicy loss_policy(Mode mode, int step_timeout_ms) {
  loss::LossPolicy p;
  p.step_timeout_ns = static_cast<std::int64_t>(step_timeout_ms) * 1'000'000;
  p.grace_ns = mode == Mode::kLockstep ? std::max(kDeathGraceNs, p.step_timeout_ns / 2) : kDeathGraceNs;
  return p;
}
}  // namespace

SimNode::SimNode(SimOptions o, const std::atomic<bool>& stop)
    : o_(std::move(o)),
      stop_(stop),
      ids_(shard_ids(o_.shard, o_.agents)),
      n_(ids_.size()),
      steps_(scenario::last_step(o_.scenario)),
      step_timeout_ns_(static_cast<std::int64_t>(o_.step_timeout_ms) * 1'000'000),
      initial_(scenario::initial_states(o_.scenario, o_.agents, o_.seed)),
      world_(std::make_unique<world::World>(shard_world(scenario::world_config(o_.scenario, initial_, o_.seed), ids_))),
      transport_(o_.vendor, o_.domain, o_.agents, o_.scenario.dt_s, envelope_for(o_.scenario.airframe), o_.playout_steps,
                 o_.security, o_.shard, o_.trace),
      detector_(n_, loss_policy(o_.mode, o_.step_timeout_ms)),
      stats_(n_, !o_.latency_out.empty(), static_cast<std::size_t>(steps_ + 1) * n_),
      commands_(n_),
      truth_(n_),
      last_used_(n_, ~0ull),
      envelope_(envelope_for(o_.scenario.airframe)),
      rejected_logged_(n_, 0),
      foreign_logged_(n_, 0),
      loss_(n_),
      replans_(o_.scenario.replans()),
      removed_(n_, 0) {
  if (!replans_) return;
  for (const scenario::Fault& f : scenario::faults_for(o_.scenario, o_.agents)) {
    const auto it = std::find(ids_.begin(), ids_.end(), f.vehicle);
    if (it != ids_.end())
      faults_.emplace_back(scenario::step_at(o_.scenario, f.lost_at_s),
                           static_cast<std::size_t>(it - ids_.begin()));
  }
  if (o_.mode == Mode::kLockstep) schedule_.emplace(plan::schedule_of(scenario::replanner_config(o_.scenario)));
  if (o_.scenario.target.moving() && o_.shard.index == 0) transport_.enable_target();
}

void SimNode::publish_states(std::uint64_t k, const std::vector<char>& to) {
  transport_.publish_states(k, world_->measured(), to, stamp_plan_);
}

void SimNode::take_revisions() {
  for (const dds::msg::Plan& pl : transport_.take_plans()) {
    const auto it = std::find(ids_.begin(), ids_.end(), pl.vehicle_id);
    if (it == ids_.end()) continue;
    const auto i = static_cast<std::size_t>(it - ids_.begin());
    if (pl.plan_id <= flown_plan_[i]) continue;
    plan::VehiclePlan vp;
    try {
      vp = wire::from_msg(pl);
    } catch (const wire::WireError&) {
      continue;  // the agent ignores it too (and says why)
    }
    flown_plan_[i] = pl.plan_id;
    recorder_->revise(i, std::move(vp), Eigen::Vector3d(pl.target_w[0], pl.target_w[1], pl.target_w[2]), 0.0);
  }
}

bool SimNode::before_states(std::uint64_t k, const std::function<void()>& record_previous) {
  bool recorded = false;
  const auto record_first = [&] {
    if (!recorded) record_previous();
    recorded = true;
  };
  for (const auto& [at, i] : faults_) {
    if (at != k) continue;
    record_first();
    world_->stop_motors(i);
    recorder_->remove(i);
    detector_.remove(i);
    leave_team(i);
    removed_[i] = 1;
    std::fprintf(stderr, "kairos-sim: [%.3f s] vehicle %u out at t = %.3f s (step %llu): scripted fault, motors stopped\n",
                 node::uptime_s(), ids_[i], world_->time_s(), static_cast<unsigned long long>(k));
  }
  if (const auto z = world_->measure_target(); z && o_.shard.index == 0) transport_.publish_target(k, world_->time_s(), *z);
  if (!schedule_ || !schedule_->due(k)) return true;
  bool anyone = false;
  for (std::size_t i = 0; i < n_; ++i) anyone = anyone || in_team(i);
  if (!anyone) return true;  // nobody left to plan for: the planner makes no revision
  record_first();
  const std::uint32_t expected = schedule_->made();
  std::vector<core::VehicleState> truth(n_);
  for (std::size_t i = 0; i < n_; ++i) truth[i] = world_->truth(i);
  // The planner's input: the true states of step k (best effort: re-sent
  // until the revision is here).
  const std::int64_t input_ns = dds::monotonic_ns();
  transport_.revision_input(expected, input_ns);
  std::int64_t next_resend = input_ns;
  for (;;) {
    std::int64_t now = dds::monotonic_ns();
    if (now >= next_resend) {
      transport_.publish_swarm(k, truth, detector_.live_flags());
      next_resend = now + kResendNs;
    }
    take_revisions();
    bool all = true;
    for (std::size_t i = 0; i < n_; ++i) all = all && (!detector_.live(i) || flown_plan_[i] >= expected);
    if (all || stop_.load()) break;
    now = dds::monotonic_ns();
    if (now - input_ns >= step_timeout_ns_) {
      std::fprintf(stderr,
                   "kairos-sim: [%.3f s] plan revision %u, due at step %llu, did not arrive from kairos-planner within %d ms "
                   "(is kairos-planner running on domain %d? --step-timeout-ms raises the bound)\n",
                   node::uptime_s(), expected, static_cast<unsigned long long>(k), o_.step_timeout_ms, o_.domain);
      gate_failed_ = true;
      return false;
    }
    transport_.wait_plans(std::min<std::int64_t>({next_resend - now, kMaxWaitNs, input_ns + step_timeout_ns_ - now}));
  }
  stamp_plan_ = expected;
  if (o_.trace)
    std::fprintf(stderr, "kairos-sim: [%.3f s] revision %u of step %llu in after %.3f ms\n", node::uptime_s(), expected,
                 static_cast<unsigned long long>(k), 1e-6 * static_cast<double>(dds::monotonic_ns() - input_ns));
  return true;
}

void SimNode::detect_locked(std::uint64_t k, std::int64_t now_ns) {
  for (std::size_t i = 0; i < n_; ++i) {
    const CommandSlot& sl = transport_.slot(i);
    if (sl.has) detector_.answer(i, sl.cmd.step, sl.recv_ns);
    if (transport_.done(i)) detector_.done(i);
    if (sl.rejected > 0 && !rejected_logged_[i]) {
      rejected_logged_[i] = 1;
      std::fprintf(stderr,
                   "kairos-sim: [%.3f s] vehicle %zu: its agent sent a non-finite or out-of-envelope command (|thrust| > "
                   "%g N or |torque| > %g N m); rejected, never integrated, the step waits for a valid one (counted in "
                   "rejected_commands)\n",
                   node::uptime_s(), static_cast<std::size_t>(ids_[i]), envelope_.thrust_bound_n, envelope_.torque_bound_nm);
    }
    if (sl.foreign > 0 && !foreign_logged_[i]) {
      foreign_logged_[i] = 1;
      std::fprintf(stderr,
                   "kairos-sim: [%.3f s] vehicle %zu: commands from a writer that is not its agent (another participant "
                   "on domain %d); ignored (counted in foreign_commands)\n",
                   node::uptime_s(), static_cast<std::size_t>(ids_[i]), o_.domain);
    }
  }
  static_assert(Transport::kNever == loss::LossDetector::kNever, "one 'never' on both sides");
  detector_.liveliness(transport_.alive_writers(), transport_.last_loss_ns());
  for (const loss::Loss& l : detector_.evaluate(now_ns)) {
    VehicleLoss& v = loss_[l.vehicle];
    world_->stop_motors(l.vehicle);
    leave_team(l.vehicle);  // the planner sees it in the swarm's alive flags: re-planned next step
    v.lost = true;
    const CommandSlot& sl = transport_.slot(l.vehicle);
    if (l.cause == loss::Cause::kDied)
      v.reason = "agent process died (liveliness lost)";
    else if (sl.rejected_since_answer)  // it does answer, but nothing it sends can be integrated
      v.reason = "agent sends invalid commands (non-finite or out of envelope; no valid one for " +
                 std::to_string(o_.step_timeout_ms) + " ms)";
    else
      v.reason = "no command for " + std::to_string(o_.step_timeout_ms) + " ms (agent hung)";
    v.lost_at_s = static_cast<double>(k) * o_.scenario.dt_s;
    std::fprintf(stderr,
                 "kairos-sim: [%.3f s] vehicle %zu LOST at t = %.3f s (step %llu): %s; motors stopped, the run goes on\n",
                 node::uptime_s(), static_cast<std::size_t>(ids_[l.vehicle]), v.lost_at_s, static_cast<unsigned long long>(k), v.reason.c_str());
  }
}

void SimNode::collect_locked(std::uint64_t k) {
  const bool hold = o_.mode == Mode::kRealtime;
  const std::uint64_t d = o_.playout_steps;
  for (std::size_t i = 0; i < n_; ++i) {
    const CommandSlot& sl = transport_.slot(i);
    if (d > 0) {
      collect_playout_locked(k, i, sl, hold);
      continue;
    }
    if (!detector_.live(i) || !sl.has || (!hold && sl.cmd.step != k)) {
      commands_[i] = core::Command{};  // lost (motors stopped), nothing yet, or interrupted
      if (!removed_[i]) ++loss_[i].missing;  // a vehicle out by the script owes nothing
      continue;
    }
    if (sl.cmd.step != last_used_[i]) {
      last_used_[i] = sl.cmd.step;
      stats_.round_trip(sl.cmd.step, ids_[i], sl.recv_ns - sl.cmd.state_stamp_ns);
    }
    commands_[i] = wire::from_msg(sl.cmd);
    if (hold) {  // zero-order hold of the newest command
      const std::uint64_t age = k >= sl.cmd.step ? k - sl.cmd.step : 0;
      stats_.command_age(i, age);
      if (age > 0) ++loss_[i].late;
    }
  }
}

// Playout: step k integrates the answer to state k - D (none before step D:
// no command can be meant for those). Real time holds the newest answer to a
// state <= k - D when that one is late or lost; the command age is counted
// from the step it was meant for (0: on time).
void SimNode::collect_playout_locked(std::uint64_t k, std::size_t i, const CommandSlot& sl, bool hold) {
  const std::uint64_t d = o_.playout_steps;
  commands_[i] = core::Command{};
  if (!detector_.live(i)) {
    if (!removed_[i]) ++loss_[i].missing;
    return;
  }
  if (k < d) return;
  const std::uint64_t target = k - d;
  const dds::msg::Command* c = sl.played(target);
  if (!c && hold && sl.has && sl.cmd.step <= target) c = &sl.cmd;  // later than the ring reaches
  if (!c || (!hold && c->step != target)) {
    ++loss_[i].missing;
    return;
  }
  if (sl.has && sl.cmd.step != last_used_[i]) {
    last_used_[i] = sl.cmd.step;
    stats_.round_trip(sl.cmd.step, ids_[i], sl.recv_ns - sl.cmd.state_stamp_ns);
  }
  commands_[i] = wire::from_msg(*c);
  if (hold) {
    const std::uint64_t age = target - c->step;
    stats_.command_age(i, age);
    if (age > 0) ++loss_[i].late;
    // A command this stale is from before an outage of its agent (a process
    // descheduled for tens of ms): its torque, held, would spin the airframe up
    // for the whole outage; without it the body rates only stay as they were.
    if (age > kStaleTorqueSteps) commands_[i].torque_b.setZero();
  }
}

void SimNode::advance(std::uint64_t k) {
  for (std::size_t i = 0; i < n_; ++i) truth_[i] = world_->truth(i);
  measured_k_ = world_->measured();  // recorded after state k+1 is out
  bool recorded = false;
  const Eigen::Vector3d target_k = world_->target().position();
  const auto record_k = [&] {
    if (replans_) {
      take_revisions();
      recorder_->target_at(target_k);
    }
    recorder_->record(k, truth_, measured_k_, commands_);
    recorded = true;
  };
  if (k < steps_) {
    world_->step(commands_);
    world_->measure();
    if (replans_ && !before_states(k + 1, record_k)) return;
    request_ns_ = dds::monotonic_ns();
    detector_.request(k + 1, request_ns_);
    publish_states(k + 1, detector_.live_flags());  // first: the agents compute k+1 while we record k
  }
  if (k % 20 == 0 || k == k_tb_ || k == steps_) transport_.publish_swarm(k, truth_, detector_.live_flags());
  if (!recorded) record_k();
}

// Waits for every live vehicle's answer to step k: re-sends the state to the
// ones that have not answered, until they answer or are lost.
record::ExitReason SimNode::run_lockstep() {
  world_->measure();
  if (replans_ && !before_states(0, [] {})) return record::ExitReason::kInterrupted;
  request_ns_ = dds::monotonic_ns();
  detector_.request(0, request_ns_);
  publish_states(0, detector_.live_flags());
  std::vector<char> owing(n_, 0);
  // Only with a reader besides the agents on the state topics (kairos-record): ack_pacer.hpp.
  std::optional<AckPacer> pacer;
  for (std::uint64_t k = 0; k <= steps_; ++k) {
    if (stop_.load()) return record::ExitReason::kInterrupted;
    std::int64_t next_resend = request_ns_ + kResendNs;
    std::unique_lock<std::mutex> l(transport_.mutex());
    for (;;) {
      const std::int64_t now = dds::monotonic_ns();
      detect_locked(k, now);
      std::size_t left = 0;
      for (std::size_t i = 0; i < n_; ++i) {
        owing[i] = detector_.owes(i) ? 1 : 0;
        if (owing[i]) ++left;
      }
      transport_.await(k, owing);
      if (left == 0 || stop_.load()) break;
      if (now >= next_resend) {  // a lost sample must not stall the run: re-send (agents repeat their answer)
        l.unlock();
        publish_states(k, owing);
        l.lock();
        next_resend += kResendNs;
        continue;
      }
      const std::int64_t wake = std::min({next_resend, request_ns_ + step_timeout_ns_, now + kMaxWaitNs});
      transport_.wait(l, std::max<std::int64_t>(wake - now, 100'000));
    }
    transport_.await(Transport::kNoStep, owing);
    if (stop_.load()) return record::ExitReason::kInterrupted;
    collect_locked(k);
    l.unlock();
    advance(k);
    if (gate_failed_) return record::ExitReason::kInterrupted;
    if (!pacer && (k + 1) % AckPacer::kCheckEvery == 0 && transport_.states_shared())
      pacer.emplace([this](std::chrono::milliseconds t) { return transport_.drain_states(t); });
    if (pacer && k < steps_) pacer->wrote(k + 1);
  }
  if (pacer && pacer->waits() > 0)
    std::fprintf(stderr, "kairos-sim: [%.3f s] paced to a state reader behind (a recorder): %llu waits, %.3f s in all\n",
                 node::uptime_s(), static_cast<unsigned long long>(pacer->waits()), pacer->waited_s());
  return record::ExitReason::kCompleted;
}

// Steps on the wall clock: step k is integrated at the end of tick k with the
// newest command each vehicle has sent by then.
record::ExitReason SimNode::run_realtime() {
  const double period_ns_f = o_.scenario.dt_s / o_.rate * 1e9;
  std::int64_t t0 = dds::monotonic_ns();
  auto tick = [&](std::uint64_t j) { return t0 + static_cast<std::int64_t>(std::llround(period_ns_f * static_cast<double>(j))); };
  // A sim starved of CPU does not catch up in a burst of back-to-back steps
  // (that would age every command by the burst length): beyond this lag the
  // wall-clock origin slips and the slip is reported (realtime_slip_s).
  const std::int64_t max_lag_ns = std::max<std::int64_t>(5'000'000, static_cast<std::int64_t>(5.0 * period_ns_f));
  world_->measure();
  if (replans_) before_states(0, [] {});
  request_ns_ = t0;
  detector_.request(0, request_ns_);
  publish_states(0, detector_.live_flags());
  for (std::uint64_t k = 0; k <= steps_; ++k) {
    const std::int64_t due = tick(k + 1);  // integration time of step k -> k+1: the end of tick k
    std::unique_lock<std::mutex> l(transport_.mutex());
    for (;;) {
      const std::int64_t now = dds::monotonic_ns();
      if (stop_.load() || now >= due) break;
      transport_.wait(l, std::min<std::int64_t>(due - now, kMaxWaitNs));
    }
    if (stop_.load()) return record::ExitReason::kInterrupted;
    const std::int64_t now = dds::monotonic_ns();
    if (now - due > static_cast<std::int64_t>(period_ns_f)) stats_.overrun();
    if (now - due > max_lag_ns) {
      stats_.slip(now - due);
      t0 += now - due;
    }
    detect_locked(k, now);
    collect_locked(k);
    l.unlock();
    advance(k);
  }
  return record::ExitReason::kCompleted;
}

int SimNode::run() {
  const scenario::SimScenario& s = o_.scenario;
  if (replans_ && o_.shard.count > 1) {
    std::fprintf(stderr, "kairos-sim: %s re-plans (a moving target or faults): fly it on one sim (drop --shard)\n", s.name.c_str());
    return node::kExitUsage;
  }
  const std::string metrics_path = o_.out_dir + "/metrics.json";
  record::RunInfo info;
  info.scenario = s.name;
  info.seed = o_.seed;
  info.agents = o_.agents;
  info.mode = o_.mode == Mode::kLockstep ? "lockstep" : "realtime";
  info.dds = dds::to_string(o_.vendor);
  info.safety_distance_m = s.mission == scenario::MissionType::kCatch ? s.catch_mission.safety_distance_m : 0.0;
  info.t_b_s = s.t_b_s();
  {
    // Figures of the plan itself (pure; the flown plans are the received ones).
    const plan::PlanResult local = scenario::make_plans(s, initial_);
    info.ring_radius_m = local.ring_radius_m;
    info.planned_min_separation_m = local.planned_min_separation_m;
  }

  std::vector<dds::msg::Plan> plans;
  std::vector<core::VehicleState> initial_truth = initial_;  // what world_->truth(i) is at step 0, for every vehicle
  for (core::VehicleState& x : initial_truth) x.q_wb.normalize();
  if (const int rc = transport_.start(initial_truth, o_.start_timeout_s, stop_, plans); rc >= 0) {
    if (rc == node::kExitInterrupted) {
      info.exit_reason = record::ExitReason::kInterrupted;
      info.failure = "interrupted before the start";
      record::write_metrics_json(metrics_path, info, record::RunMetrics{});
    }
    return rc;
  }
  const double time_to_start_s = node::uptime_s();

  std::vector<plan::VehiclePlan> vplans;
  vplans.reserve(n_);
  for (std::size_t i = 0; i < n_; ++i) vplans.push_back(wire::from_msg(plans[i]));
  {
    const auto& p0 = vplans.front();
    const double t_b = p0.phases.empty() ? 0.0 : p0.phases.front().t_tbg_end_s;
    k_tb_ = scenario::step_at(s, t_b);
  }
  record::RecorderOptions ro;
  ro.csv_path = o_.out_dir + "/trajectory.csv";
  ro.log_every = scenario::log_every(s, o_.log_hz, o_.agents);  // the swarm's: every shard logs the same steps
  ro.dt_s = s.dt_s;
  if (o_.shard.count > 1) ro.positions_path = o_.out_dir + "/" + kPositionsFile;
  recorder_ = std::make_unique<record::Recorder>(vplans, ro);
  if (replans_) {
    if (s.target.moving()) recorder_->follow_target(s.catch_mission.target_w);
    flown_plan_.clear();
    for (const auto& vp : vplans) flown_plan_.push_back(vp.plan_id);
    // Every fix must reach the planner: its reader matched before the first.
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(o_.start_timeout_s);
    while (o_.scenario.target.moving() && o_.shard.index == 0 && !transport_.target_matched()) {
      if (stop_.load()) return node::kExitInterrupted;
      if (std::chrono::steady_clock::now() >= until) {
        std::fprintf(stderr, "kairos-sim: nobody reads kairos/target on domain %d within %.0f s (is kairos-planner running?)\n",
                     o_.domain, o_.start_timeout_s);
        return node::kExitMiddleware;
      }
      std::this_thread::sleep_for(5ms);
    }
  }
  std::fprintf(stderr, "kairos-sim: %zu agent(s) ready after %.2f s; flying %s (%s, domain %d)\n", n_, time_to_start_s,
               info.mode.c_str(), info.dds.c_str(), o_.domain);

  const auto t_start = std::chrono::steady_clock::now();
  const record::ExitReason exit_reason = o_.mode == Mode::kLockstep ? run_lockstep() : run_realtime();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  record::RunMetrics m = recorder_->finish();
  bool any_lost = false;
  std::unique_lock<std::mutex> counts_lock(transport_.mutex());  // the listeners still count
  for (std::size_t i = 0; i < n_; ++i) {
    record::VehicleMetrics& v = m.vehicles[i];
    // The sim rejects before the World (which would hold the last valid command): only valid commands reach it.
    v.rejected_commands = transport_.slot(i).rejected;
    v.foreign_commands = transport_.slot(i).foreign;
    v.states_published = transport_.states_published(i);
    v.late_commands = loss_[i].late;
    v.missing_commands = loss_[i].missing;
    v.lost = loss_[i].lost;
    v.lost_reason = loss_[i].reason;
    v.lost_at_s = loss_[i].lost_at_s;
    v.replan_latency_max_s = std::max(v.replan_latency_max_s, 1e-9 * static_cast<double>(transport_.replan_latency_max_ns(i)));
    any_lost = any_lost || v.lost;
  }
  counts_lock.unlock();
  m.transport = stats_.summary(time_to_start_s, o_.mode == Mode::kRealtime, o_.rate);
  if (m.transport->realtime) m.transport->realtime->vehicle_age = by_id(m.transport->realtime->vehicle_age, ids_, o_.agents);
  info.wall_s = wall_s;
  info.exit_reason = exit_reason;
  const bool completed = exit_reason == record::ExitReason::kCompleted;
  std::string why;
  info.success = completed && record::meets(m, shard_criteria(s.success, o_.shard), &why);
  info.failure = completed ? why : gate_failed_ ? "a plan revision did not arrive from kairos-planner" : "interrupted before the end";
  if (o_.shard.count > 1) {
    info.shard = shard_info(o_.shard, m, s.success);
    info.shard->dt_s = s.dt_s;
  }
  record::write_metrics_json(metrics_path, info, m);
  if (!o_.latency_out.empty() && !stats_.write_latency_csv(o_.latency_out))  // kairos-bench latency record (lockstep)
    std::fprintf(stderr, "kairos-sim: cannot write --latency-out %s\n", o_.latency_out.c_str());

  // Best effort swarm: repeat the last sample so monitors see the end.
  for (std::size_t i = 0; i < n_; ++i) truth_[i] = world_->truth(i);
  for (int r = 0; r < 3; ++r) {
    transport_.publish_swarm(m.steps ? m.steps - 1 : 0, truth_, detector_.live_flags());
    std::this_thread::sleep_for(5ms);
  }
  if (!transport_.drain_states(2000ms))
    std::fprintf(stderr, "kairos-sim: some state samples still unacknowledged after 2 s (a reader, e.g. a recorder, missed them)\n");

  std::printf("kairos-sim: %s, %zu vehicle(s)%s, %s over %s: %s\n", s.name.c_str(), n_,
              o_.shard.count > 1 ? (" (shard " + std::to_string(o_.shard.index) + "/" + std::to_string(o_.shard.count) + ")").c_str() : "", info.mode.c_str(), info.dds.c_str(),
              info.success ? "success" : ("FAILED: " + info.failure).c_str());
  for (const auto& v : m.vehicles) {
    if (v.id >= 8 && n_ > 10) continue;
    std::printf("  vehicle %u: e(t_b) = %.3f mm, RMS after t_b = %.3f mm%s\n", v.id, v.arrival_error_m * 1e3,
                v.rms_error_after_tb_m * 1e3, v.lost ? (", LOST: " + v.lost_reason).c_str() : "");
  }
  std::printf("  %.1f s simulated in %.2f s (%.2fx real time), start %.2f s, command RTT p50 %.0f us p99 %.0f us\n",
              m.sim_s, wall_s, wall_s > 0 ? m.sim_s / wall_s : 0.0, time_to_start_s, stats_.rtt_percentile_us(0.5),
              stats_.rtt_percentile_us(0.99));
  std::fflush(stdout);
  if (gate_failed_) return node::kExitMiddleware;
  if (exit_reason == record::ExitReason::kInterrupted) return node::kExitInterrupted;
  return info.success && !any_lost ? node::kExitOk : node::kExitCriteria;
}

}  // namespace kairos::sim_node
