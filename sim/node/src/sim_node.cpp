#include "sim_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "kairos/node/common.hpp"
#include "kairos/record/metrics_json.hpp"
#include "kairos/wire/wire.hpp"

namespace kairos::sim_node {

namespace msg = dds::msg;
using namespace std::chrono_literals;

namespace {
constexpr std::size_t kAgeBins = 64;            // realtime command age histogram: 0..62, 63 = ">= 63"
constexpr std::size_t kRttBinsUs = 20000;       // 1 us bins up to 20 ms, last = overflow
// Before blaming the silent agents for a liveliness loss, they must stay
// silent this long (and the alive count must still be short). On a starved
// host a live agent's 400 ms lease can lapse and come back; 300 ms of silence
// on top keeps such an agent flying, while a dead one is still named within
// ~0.7 s of its death (lease + grace).
constexpr std::int64_t kDeathGraceNs = 300'000'000;
constexpr std::int64_t kResendNs = 100'000'000;      // lockstep: re-send an unanswered state after this
const char* kReasonDied = "agent process died (liveliness lost)";

double percentile(const std::vector<std::uint64_t>& hist, double q) {
  std::uint64_t total = 0;
  for (auto c : hist) total += c;
  if (total == 0) return 0.0;
  const double want = q * static_cast<double>(total);
  std::uint64_t acc = 0;
  for (std::size_t i = 0; i < hist.size(); ++i) {
    acc += hist[i];
    if (static_cast<double>(acc) >= want) return static_cast<double>(i);
  }
  return static_cast<double>(hist.size() - 1);
}
double hist_max(const std::vector<std::uint64_t>& hist) {
  for (std::size_t i = hist.size(); i-- > 0;)
    if (hist[i]) return static_cast<double>(i);
  return 0.0;
}
std::string id_list(const std::vector<std::size_t>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i == 8 && ids.size() > 10) return s + ", ... (" + std::to_string(ids.size()) + " in all)";
    s += (i ? "," : "") + std::to_string(ids[i]);
  }
  return s;
}
const char* phase_name(std::uint8_t p) {
  switch (p) {
    case 0: return "starting";
    case 1: return "waiting_plan";
    case 2: return "flying";
    case 3: return "done";
    default: return "error";
  }
}
}  // namespace

SimNode::SimNode(SimOptions o, const std::atomic<bool>& stop) : o_(std::move(o)), stop_(stop) {
  const scenario::SimScenario& s = o_.scenario;
  n_ = o_.agents;
  steps_ = scenario::last_step(s);
  initial_ = scenario::initial_states(s, n_, o_.seed);
  world_ = std::make_unique<world::World>(scenario::world_config(s, initial_, o_.seed));
  plans_.resize(n_);
  have_plan_.assign(n_, 0);
  slots_.resize(n_);
  agents_.resize(n_);
  live_.assign(n_, 1);
  nonfinite_logged_.assign(n_, 0);
  loss_.resize(n_);
  dead_.assign(n_, 0);
  age_hist_.assign(n_, std::vector<std::uint64_t>(kAgeBins, 0));
  rtt_hist_us_.assign(kRttBinsUs, 0);
  if (!o_.latency_out.empty()) latency_.reserve(static_cast<std::size_t>(steps_ + 1) * n_);

  dds::ParticipantOptions po;
  po.name = "kairos-sim";
  p_ = dds::make_participant(o_.vendor, o_.domain, po);
  swarm_w_ = p_->create_writer<msg::SwarmState>("kairos/swarm", dds::QosProfile::Swarm);
  plan_r_ = p_->create_reader<msg::Plan>("kairos/plan", dds::QosProfile::Plan);
  status_r_ = p_->create_reader<msg::AgentStatus>("kairos/status", dds::QosProfile::Status);
  state_w_.reserve(n_);
  cmd_r_.reserve(n_);  // never reallocated: the listeners below index into it
  for (std::size_t i = 0; i < n_; ++i) {
    const std::string base = "kairos/vehicle/" + std::to_string(i);
    state_w_.push_back(p_->create_writer<msg::VehicleState>(base + "/state", dds::QosProfile::State));
    cmd_r_.push_back(p_->create_reader<msg::Command>(base + "/command", dds::QosProfile::Command));
  }
  for (std::size_t i = 0; i < n_; ++i) {
    cmd_r_[i].on_data([this, i] {
      bool last_answer = false;
      {
        std::lock_guard<std::mutex> l(mu_);
        while (auto c = cmd_r_[i].take_one()) {
          if (c->id != i) continue;
          Slot& sl = slots_[i];
          if (sl.has && c->step < sl.cmd.step) continue;  // keep the newest
          const bool had_awaited = sl.has && sl.cmd.step == awaited_step_;
          sl.has = true;
          sl.cmd = *c;
          sl.recv_ns = dds::monotonic_ns();
          if (!had_awaited && c->step == awaited_step_ && live_[i] && awaited_left_ > 0 && --awaited_left_ == 0)
            last_answer = true;
        }
      }
      if (last_answer) cv_.notify_one();
    });
  }
  status_r_.on_data([this] {
    std::lock_guard<std::mutex> l(mu_);
    while (auto st = status_r_.take_one()) {
      if (st->id >= n_) continue;
      AgentSeen& a = agents_[st->id];
      a.seen = true;
      a.phase = st->phase;
      a.note = st->note_str();
    }
  });
  status_r_.on_liveliness([this](const dds::LivelinessStatus& ls) {
    if (std::getenv("KAIROS_SIM_DEBUG"))
      std::fprintf(stderr, "kairos-sim: [%.3f s] liveliness alive=%d not_alive=%d (changes %+d %+d)\n", node::uptime_s(),
                   ls.alive_count, ls.not_alive_count, ls.alive_count_change, ls.not_alive_count_change);
    {
      std::lock_guard<std::mutex> l(mu_);
      alive_writers_ = ls.alive_count;
      // Cyclone reports a dead writer as not alive; Fast DDS as one alive writer fewer.
      if (ls.not_alive_count_change > 0 || ls.alive_count_change < 0) death_event_ns_ = dds::monotonic_ns();
    }
    cv_.notify_all();
  });
}

SimNode::~SimNode() {
  for (auto& r : cmd_r_) r.on_data({});
  if (status_r_) {
    status_r_.on_data({});
    status_r_.on_liveliness({});
  }
}

void SimNode::publish_swarm(std::uint64_t k, const std::vector<core::VehicleState>& truth) {
  const double t = static_cast<double>(k) * o_.scenario.dt_s;
  const std::size_t chunks = wire::swarm_chunks(n_);
  for (std::size_t c = 0; c < chunks; ++c)
    swarm_w_.write(wire::to_swarm_chunk(static_cast<std::uint32_t>(c), k, t, truth, live_));
}

void SimNode::publish_states(std::uint64_t k, const std::vector<core::VehicleState>& measured,
                             const std::vector<char>& which) {
  const double t = static_cast<double>(k) * o_.scenario.dt_s;
  for (std::size_t i = 0; i < n_; ++i)
    if (which[i]) state_w_[i].write(wire::to_msg(static_cast<std::uint32_t>(i), k, t, measured[i], dds::monotonic_ns()));
}

void SimNode::lose(std::size_t i, std::uint64_t k, const std::string& reason) {
  if (!live_[i]) return;
  live_[i] = 0;
  // No longer expected among the alive Status writers: a hung agent that
  // exits later must not make the count blame another vehicle.
  dead_[i] = 1;
  world_->stop_motors(i);
  loss_[i].lost = true;
  loss_[i].lost_reason = reason;
  loss_[i].lost_at_s = static_cast<double>(k) * o_.scenario.dt_s;
  std::fprintf(stderr, "kairos-sim: [%.3f s] vehicle %zu LOST at t = %.3f s (step %llu): %s; motors stopped, the run goes on\n",
               node::uptime_s(), i, loss_[i].lost_at_s, static_cast<unsigned long long>(k), reason.c_str());
}

// Liveliness says how many Status writers are alive, not which: the agents
// whose writers are expected alive (not known dead, not done) minus the alive
// count is the number of dead agents still to be named. They are the ones
// that do not answer once the live agents have had time to.
void SimNode::attribute_deaths_locked(std::uint64_t k, std::int64_t now, std::int64_t silent_since,
                                      std::vector<std::size_t>& silent) {
  int expected = 0;
  for (std::size_t i = 0; i < n_; ++i)
    if (!dead_[i] && !(agents_[i].seen && agents_[i].phase == msg::AgentStatus::kDone)) ++expected;
  const int unnamed = expected - alive_writers_;
  if (unnamed <= 0 || death_event_ns_ == 0 || now - death_event_ns_ < kDeathGraceNs || now - silent_since < kDeathGraceNs ||
      silent.empty())
    return;
  if (silent.size() > static_cast<std::size_t>(unnamed)) return;  // wait: the live ones still answer
  for (std::size_t i : silent) {
    dead_[i] = 1;
    lose(i, k, kReasonDied);
  }
  silent.clear();
}

void SimNode::check_nonfinite(std::uint64_t k, const std::vector<core::Command>& commands) {
  for (std::size_t i = 0; i < n_; ++i) {
    if (nonfinite_logged_[i] || core::is_finite(commands[i])) continue;
    nonfinite_logged_[i] = 1;
    std::fprintf(stderr,
                 "kairos-sim: vehicle %zu sent a non-finite command at step %llu (thrust %g); it is not integrated, the "
                 "last valid command is held (counted in rejected_commands)\n",
                 i, static_cast<unsigned long long>(k), commands[i].thrust_n);
  }
}

int SimNode::start() {
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration<double>(o_.start_timeout_s);
  auto next_swarm = t0;
  std::vector<core::VehicleState> truth(n_);
  for (std::size_t i = 0; i < n_; ++i) truth[i] = world_->truth(i);
  for (;;) {
    if (stop_.load()) return node::kExitInterrupted;
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_swarm) {
      publish_swarm(0, truth);  // the planner plans from exactly these (true) initial states
      next_swarm += 100ms;
    }
    while (auto pl = plan_r_.take_one()) {
      if (pl->n_vehicles != n_) {
        std::fprintf(stderr, "kairos-sim: the plan is for %u vehicles but this sim runs --agents %zu (use the same N everywhere)\n",
                     pl->n_vehicles, n_);
        return node::kExitUsage;
      }
      if (pl->vehicle_id < n_) {
        plans_[pl->vehicle_id] = *pl;
        have_plan_[pl->vehicle_id] = 1;
      }
    }
    std::vector<std::size_t> no_plan, not_ready, unmatched, failed;
    std::string failed_notes;
    {
      std::lock_guard<std::mutex> l(mu_);
      for (std::size_t i = 0; i < n_; ++i) {
        if (!have_plan_[i]) no_plan.push_back(i);
        const AgentSeen& a = agents_[i];
        if (a.seen && a.phase == msg::AgentStatus::kError) {
          failed.push_back(i);
          failed_notes += " [" + std::to_string(i) + ": " + a.note + "]";
        } else if (!a.seen || a.phase < msg::AgentStatus::kFlying) {
          not_ready.push_back(i);
        }
      }
    }
    for (std::size_t i = 0; i < n_; ++i)
      if (state_w_[i].matched_count() < 1 || cmd_r_[i].matched_count() < 1) unmatched.push_back(i);
    if (!failed.empty()) {
      std::fprintf(stderr, "kairos-sim: agent(s) %s reported an error:%s\n", id_list(failed).c_str(), failed_notes.c_str());
      return node::kExitMiddleware;
    }
    if (no_plan.empty() && not_ready.empty() && unmatched.empty()) break;
    if (now >= deadline) {
      std::string why;
      if (!no_plan.empty()) why += " no plan for vehicle(s) " + id_list(no_plan) + " (is kairos-planner running?);";
      if (!not_ready.empty()) {
        why += " agent(s) not ready:";
        std::lock_guard<std::mutex> l(mu_);
        for (std::size_t j = 0; j < not_ready.size() && j < 10; ++j) {
          const AgentSeen& a = agents_[not_ready[j]];
          why += (j ? ", " : " ") + std::to_string(not_ready[j]) + (a.seen ? std::string(" (") + phase_name(a.phase) + ")" : " (never seen)");
        }
        why += ";";
      }
      if (!unmatched.empty()) why += " state/command topics of vehicle(s) " + id_list(unmatched) + " not matched;";
      why.pop_back();
      std::fprintf(stderr, "kairos-sim: start timeout after %.0f s on domain %d:%s\n", o_.start_timeout_s, o_.domain,
                   why.c_str());
      return node::kExitMiddleware;
    }
    plan_r_.wait_for_data(10ms);
  }
  {
    std::lock_guard<std::mutex> l(mu_);
    dead_.assign(n_, 0);
    alive_writers_ = status_r_.liveliness().alive_count;
  }
  return -1;
}

void SimNode::run_lockstep(std::vector<core::Command>& commands, std::string& exit_reason) {
  const std::int64_t timeout_ns = static_cast<std::int64_t>(o_.step_timeout_ms) * 1'000'000;
  std::vector<core::VehicleState> truth(n_);
  std::vector<char> resend(n_, 0);
  std::vector<std::size_t> pending;
  std::vector<core::VehicleState> measured_k, measured_rec;
  std::int64_t t_pub_next = 0;
  for (std::uint64_t k = 0; k <= steps_; ++k) {
    if (stop_.load()) {
      exit_reason = "interrupted";
      return;
    }
    if (k == 0) {
      measured_k = world_->measure();
      t_pub_next = dds::monotonic_ns();
      publish_states(0, measured_k, live_);
    }
    const auto& measured = measured_k;
    const std::int64_t t_pub = t_pub_next;
    std::int64_t next_resend = t_pub + kResendNs;
    {
      std::unique_lock<std::mutex> l(mu_);
      awaited_step_ = k;
      for (;;) {
        pending.clear();
        for (std::size_t i = 0; i < n_; ++i)
          if (live_[i] && !(slots_[i].has && slots_[i].cmd.step == k)) pending.push_back(i);
        awaited_left_ = pending.size();
        if (pending.empty()) break;
        if (stop_.load()) break;
        const std::int64_t now = dds::monotonic_ns();
        attribute_deaths_locked(k, now, t_pub, pending);
        if (pending.empty()) break;
        if (now - t_pub >= timeout_ns) {
          const std::string reason = "no command for " + std::to_string(o_.step_timeout_ms) + " ms (agent hung)";
          for (std::size_t i : pending) lose(i, k, reason);
          break;
        }
        if (now >= next_resend) {  // a lost sample must not stall the run: re-send (agents repeat their answer)
          std::fill(resend.begin(), resend.end(), 0);
          for (std::size_t i : pending) resend[i] = 1;
          l.unlock();
          publish_states(k, measured, resend);
          l.lock();
          next_resend += kResendNs;
          continue;
        }
        const std::int64_t wake = std::min({next_resend, t_pub + timeout_ns, now + 20'000'000});
        cv_.wait_for(l, std::chrono::nanoseconds(std::max<std::int64_t>(wake - now, 100'000)));
      }
      if (stop_.load()) {
        exit_reason = "interrupted";
        return;
      }
      for (std::size_t i = 0; i < n_; ++i) {
        if (live_[i] && slots_[i].has && slots_[i].cmd.step == k) {
          commands[i] = wire::from_msg(slots_[i].cmd);
          const std::int64_t rtt_us = (slots_[i].recv_ns - slots_[i].cmd.state_stamp_ns) / 1000;
          ++rtt_hist_us_[static_cast<std::size_t>(std::clamp<std::int64_t>(rtt_us, 0, kRttBinsUs - 1))];
          if (!o_.latency_out.empty())
            latency_.push_back({k, static_cast<std::uint32_t>(i), slots_[i].recv_ns - slots_[i].cmd.state_stamp_ns});
        } else {
          commands[i] = core::Command{};  // lost (motors stopped) or interrupted
          ++loss_[i].missing_commands;
        }
      }
    }
    for (std::size_t i = 0; i < n_; ++i) truth[i] = world_->truth(i);
    check_nonfinite(k, commands);
    if (k % 20 == 0 || k == k_tb_ || k == steps_) publish_swarm(k, truth);
    measured_rec.swap(measured_k);  // step k's measurement, recorded below
    if (k < steps_) {
      world_->step(commands);
      measured_k = world_->measure();
      t_pub_next = dds::monotonic_ns();
      publish_states(k + 1, measured_k, live_);  // the agents compute k+1 while we record k
    }
    recorder_->record(k, truth, measured_rec, commands);
  }
}

void SimNode::run_realtime(std::vector<core::Command>& commands, std::string& exit_reason) {
  const std::int64_t timeout_ns = static_cast<std::int64_t>(o_.step_timeout_ms) * 1'000'000;
  const double period_ns_f = o_.scenario.dt_s / o_.rate * 1e9;
  const std::int64_t stale_steps = std::max<std::int64_t>(10, static_cast<std::int64_t>(std::ceil(2e7 / period_ns_f)));
  std::vector<core::VehicleState> truth(n_);
  std::vector<std::size_t> silent;
  std::int64_t t0 = dds::monotonic_ns();
  auto tick = [&](std::uint64_t j) { return t0 + static_cast<std::int64_t>(std::llround(period_ns_f * static_cast<double>(j))); };
  // A sim starved of CPU does not catch up in a burst of back-to-back steps
  // (that would age every command by the burst length): beyond this lag the
  // wall-clock origin slips and the slip is reported (realtime_slip_s).
  const std::int64_t max_lag_ns = std::max<std::int64_t>(5'000'000, static_cast<std::int64_t>(5.0 * period_ns_f));
  world_->measure();
  publish_states(0, world_->measured(), live_);
  std::vector<std::int64_t> last_new_ns(n_, t0);
  std::vector<core::VehicleState> rec_measured;
  std::vector<std::uint64_t> last_seen_step(n_, ~0ull);
  for (std::uint64_t k = 0; k <= steps_; ++k) {
    // Integration time of step k -> k+1: the end of tick k.
    const std::int64_t due = tick(k + 1);
    {
      std::unique_lock<std::mutex> l(mu_);
      for (;;) {
        const std::int64_t now = dds::monotonic_ns();
        if (stop_.load() || now >= due) break;
        cv_.wait_for(l, std::chrono::nanoseconds(std::min<std::int64_t>(due - now, 20'000'000)));
      }
      if (stop_.load()) {
        exit_reason = "interrupted";
        return;
      }
      const std::int64_t now = dds::monotonic_ns();
      if (now - due > static_cast<std::int64_t>(period_ns_f)) ++overruns_;
      if (now - due > max_lag_ns) {
        slip_ns_ += now - due;
        t0 += now - due;
      }
      // Lost detection: liveliness (dead) first, then silence (hung).
      silent.clear();
      for (std::size_t i = 0; i < n_; ++i) {
        if (!live_[i]) continue;
        const std::int64_t newest = slots_[i].has ? static_cast<std::int64_t>(slots_[i].cmd.step) : -1;
        if (static_cast<std::int64_t>(k) - newest > stale_steps) silent.push_back(i);
      }
      std::sort(silent.begin(), silent.end(), [&](std::size_t a, std::size_t b) {
        const auto sa = slots_[a].has ? static_cast<std::int64_t>(slots_[a].cmd.step) : -1;
        const auto sb = slots_[b].has ? static_cast<std::int64_t>(slots_[b].cmd.step) : -1;
        return sa < sb;
      });
      {
        int expected = 0;
        for (std::size_t i = 0; i < n_; ++i)
          if (!dead_[i] && !(agents_[i].seen && agents_[i].phase == msg::AgentStatus::kDone)) ++expected;
        const int unnamed = expected - alive_writers_;
        if (unnamed > 0 && death_event_ns_ != 0 && now - death_event_ns_ >= kDeathGraceNs) {
          for (std::size_t j = 0; j < silent.size() && j < static_cast<std::size_t>(unnamed); ++j) {
            dead_[silent[j]] = 1;
            lose(silent[j], k, kReasonDied);
          }
        }
      }
      for (std::size_t i = 0; i < n_; ++i) {
        if (!live_[i]) {
          commands[i] = core::Command{};
          ++loss_[i].missing_commands;
          continue;
        }
        const Slot& sl = slots_[i];
        if (sl.has && sl.cmd.step != last_seen_step[i]) {
          last_seen_step[i] = sl.cmd.step;
          last_new_ns[i] = sl.recv_ns;
          const std::int64_t rtt_us = (sl.recv_ns - sl.cmd.state_stamp_ns) / 1000;
          ++rtt_hist_us_[static_cast<std::size_t>(std::clamp<std::int64_t>(rtt_us, 0, kRttBinsUs - 1))];
        }
        if (now - last_new_ns[i] >= timeout_ns) {
          lose(i, k, "no command for " + std::to_string(o_.step_timeout_ms) + " ms (agent hung)");
          commands[i] = core::Command{};
          ++loss_[i].missing_commands;
          continue;
        }
        if (!sl.has) {  // nothing yet: motors idle this step
          commands[i] = core::Command{};
          ++loss_[i].missing_commands;
          continue;
        }
        commands[i] = wire::from_msg(sl.cmd);  // zero-order hold of the newest command
        const std::uint64_t age = k >= sl.cmd.step ? k - sl.cmd.step : 0;
        ++age_hist_[i][std::min<std::uint64_t>(age, kAgeBins - 1)];
        if (age > 0) ++loss_[i].late_commands;
      }
    }
    for (std::size_t i = 0; i < n_; ++i) truth[i] = world_->truth(i);
    check_nonfinite(k, commands);
    rec_measured = world_->measured();  // step k's measurement, recorded after state k+1 is out
    if (k < steps_) {
      world_->step(commands);
      world_->measure();
      publish_states(k + 1, world_->measured(), live_);  // first: the agents' 1-period budget starts here
    }
    if (k % 20 == 0 || k == k_tb_ || k == steps_) publish_swarm(k, truth);
    recorder_->record(k, truth, rec_measured, commands);
  }
}

int SimNode::run() {
  const scenario::SimScenario& s = o_.scenario;
  const int rc_start = start();
  const std::string metrics_path = o_.out_dir + "/metrics.json";
  record::RunInfo info;
  info.scenario = s.name;
  info.seed = o_.seed;
  info.agents = n_;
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
  if (rc_start >= 0) {
    if (rc_start == node::kExitInterrupted) {
      info.exit_reason = "interrupted";
      info.failure = "interrupted before the start";
      record::write_metrics_json(metrics_path, info, record::RunMetrics{});
    }
    return rc_start;
  }
  time_to_start_s_ = node::uptime_s();

  std::vector<plan::VehiclePlan> vplans;
  vplans.reserve(n_);
  for (std::size_t i = 0; i < n_; ++i) vplans.push_back(wire::from_msg(plans_[i]));
  {
    const auto& p0 = vplans.front();
    const double t_b = p0.phases.empty() ? 0.0 : p0.phases.front().t_tbg_end_s;
    k_tb_ = static_cast<std::uint64_t>(std::llround(t_b / s.dt_s));
  }
  record::RecorderOptions ro;
  ro.csv_path = o_.out_dir + "/trajectory.csv";
  ro.log_every = scenario::log_every(s, o_.log_hz, n_);
  ro.dt_s = s.dt_s;
  recorder_ = std::make_unique<record::Recorder>(vplans, ro);
  std::fprintf(stderr, "kairos-sim: %zu agent(s) ready after %.2f s; flying %s (%s, domain %d)\n", n_, time_to_start_s_,
               info.mode.c_str(), info.dds.c_str(), o_.domain);

  std::vector<core::Command> commands(n_);
  std::string exit_reason = "completed";
  const auto t_start = std::chrono::steady_clock::now();
  if (o_.mode == Mode::kLockstep) run_lockstep(commands, exit_reason);
  else run_realtime(commands, exit_reason);
  wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  record::RunMetrics m = recorder_->finish();
  bool any_lost = false;
  for (std::size_t i = 0; i < n_; ++i) {
    record::VehicleMetrics& v = m.vehicles[i];
    v.rejected_commands = world_->counters(i).rejected_nonfinite;
    v.late_commands = loss_[i].late_commands;
    v.missing_commands = loss_[i].missing_commands;
    v.lost = loss_[i].lost;
    v.lost_reason = loss_[i].lost_reason;
    v.lost_at_s = loss_[i].lost_at_s;
    any_lost = any_lost || v.lost;
  }
  info.wall_s = wall_s_;
  info.exit_reason = exit_reason;
  std::string why;
  info.success = exit_reason == "completed" && record::meets(m, s.success, &why);
  info.failure = exit_reason == "completed" ? why : "interrupted before the end";
  record::write_metrics_json(metrics_path, info, m);
  if (!o_.latency_out.empty()) {  // kairos-bench latency record (lockstep only)
    if (FILE* f = std::fopen(o_.latency_out.c_str(), "w")) {
      std::fprintf(f, "step,vehicle,rtt_ns\n");
      for (const LatencyRow& r : latency_)
        std::fprintf(f, "%llu,%u,%lld\n", static_cast<unsigned long long>(r.step), r.vehicle, static_cast<long long>(r.rtt_ns));
      std::fclose(f);
    } else {
      std::fprintf(stderr, "kairos-sim: cannot write --latency-out %s\n", o_.latency_out.c_str());
    }
  }

  // Transport figures (added fields; the rest of metrics.json is the shared contract).
  {
    nlohmann::json j;
    {
      std::ifstream f(metrics_path);
      j = nlohmann::json::parse(f, nullptr, false);
    }
    if (!j.is_discarded()) {
      j["time_to_start_s"] = time_to_start_s_;
      j["command_rtt_p50_us"] = percentile(rtt_hist_us_, 0.50);
      j["command_rtt_p99_us"] = percentile(rtt_hist_us_, 0.99);
      j["command_rtt_max_us"] = hist_max(rtt_hist_us_);
      if (o_.mode == Mode::kRealtime) {
        std::vector<std::uint64_t> all(kAgeBins, 0);
        for (std::size_t i = 0; i < n_; ++i) {
          for (std::size_t b = 0; b < kAgeBins; ++b) all[b] += age_hist_[i][b];
          auto& jv = j["vehicles"][i];
          jv["command_age_p50_steps"] = percentile(age_hist_[i], 0.50);
          jv["command_age_p99_steps"] = percentile(age_hist_[i], 0.99);
          jv["command_age_max_steps"] = hist_max(age_hist_[i]);
        }
        j["rate"] = o_.rate;
        j["realtime_overruns"] = overruns_;
        j["realtime_slip_s"] = static_cast<double>(slip_ns_) * 1e-9;
        j["command_age_p50_steps"] = percentile(all, 0.50);
        j["command_age_p99_steps"] = percentile(all, 0.99);
        j["command_age_max_steps"] = hist_max(all);
        nlohmann::json h = nlohmann::json::object();  // age [steps] -> count ("63" means >= 63)
        for (std::size_t b = 0; b < kAgeBins; ++b)
          if (all[b]) h[std::to_string(b)] = all[b];
        j["command_age_histogram"] = h;
      }
      const std::string tmp = metrics_path + ".tmp";
      {
        std::ofstream f(tmp);
        f << j.dump(2) << '\n';
      }
      std::rename(tmp.c_str(), metrics_path.c_str());
    }
  }
  // Best effort swarm: repeat the last sample so monitors see the end.
  {
    std::vector<core::VehicleState> truth(n_);
    for (std::size_t i = 0; i < n_; ++i) truth[i] = world_->truth(i);
    for (int r = 0; r < 3; ++r) {
      publish_swarm(m.steps ? m.steps - 1 : 0, truth);
      std::this_thread::sleep_for(5ms);
    }
  }

  std::printf("kairos-sim: %s, %zu vehicle(s), %s over %s: %s\n", s.name.c_str(), n_, info.mode.c_str(), info.dds.c_str(),
              info.success ? "success" : ("FAILED: " + info.failure).c_str());
  for (const auto& v : m.vehicles) {
    if (v.id >= 8 && n_ > 10) continue;
    std::printf("  vehicle %u: e(t_b) = %.3f mm, RMS after t_b = %.3f mm%s\n", v.id, v.arrival_error_m * 1e3,
                v.rms_error_after_tb_m * 1e3, v.lost ? (", LOST: " + v.lost_reason).c_str() : "");
  }
  std::printf("  %.1f s simulated in %.2f s (%.2fx real time), start %.2f s, command RTT p50 %.0f us p99 %.0f us\n",
              m.sim_s, wall_s_, wall_s_ > 0 ? m.sim_s / wall_s_ : 0.0, time_to_start_s_, percentile(rtt_hist_us_, 0.5),
              percentile(rtt_hist_us_, 0.99));
  std::fflush(stdout);
  if (exit_reason == "interrupted") return node::kExitInterrupted;
  return info.success && !any_lost ? node::kExitOk : node::kExitCriteria;
}

}  // namespace kairos::sim_node
