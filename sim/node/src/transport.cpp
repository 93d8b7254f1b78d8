#include "transport.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "kairos/dds/topics.hpp"
#include "kairos/node/common.hpp"
#include "kairos/wire/wire.hpp"

namespace kairos::sim_node {

namespace msg = dds::msg;
using namespace std::chrono_literals;

namespace {
std::string id_list(const std::vector<std::uint32_t>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i == 8 && ids.size() > 10) return s + ", ... (" + std::to_string(ids.size()) + " in all)";
    s += (i ? "," : "") + std::to_string(ids[i]);
  }
  return s;
}
const char* phase_name(std::uint8_t p) {
  switch (p) {
    case msg::AgentStatus::kStarting: return "starting";
    case msg::AgentStatus::kWaitingPlan: return "waiting_plan";
    case msg::AgentStatus::kFlying: return "flying";
    case msg::AgentStatus::kDone: return "done";
    default: return "error";
  }
}
}  // namespace

Transport::Transport(dds::Vendor vendor, int domain, std::size_t vehicles, double dt_s, CommandEnvelope envelope,
                     std::uint64_t playout_steps, const dds::Security& security, const ShardSpec& shard, bool trace)
    : shard_(shard),
      n_total_(vehicles),
      ids_(shard_ids(shard, vehicles)),
      local_(vehicles, kNotOurs),
      n_(ids_.size()),
      domain_(domain),
      dt_s_(dt_s),
      envelope_(envelope),
      slots_(n_),
      agents_(n_),
      awaiting_(n_, 0),
      switches_(n_, {0u, 0}) {
  for (std::size_t i = 0; i < n_; ++i) local_[ids_[i]] = i;
  states_published_.assign(n_, 0);
  if (playout_steps > 0)
    for (auto& sl : slots_) sl.playout.resize(playout_steps + kPlayoutSlack);
  dds::ParticipantOptions po;
  po.name = "kairos-sim";
  po.security = security;
  p_ = dds::make_participant(vendor, domain, po);
  swarm_w_ = dds::topics::kSwarm.writer(*p_);
  plan_r_ = dds::topics::kPlan.reader(*p_);
  status_r_ = dds::topics::kStatus.reader(*p_);
  state_w_.reserve(n_);
  cmd_r_.reserve(n_);  // never reallocated: the listeners below index into it
  for (std::size_t i = 0; i < n_; ++i) {
    const std::uint32_t id = ids_[i];
    state_w_.push_back(dds::topics::vehicle_state(id).writer(*p_));
    // With a playout the command reader is best effort (the Swarm profile: keep-last 1, volatile; it matches
    // the agents' reliable writers): a reliable reader holds every later command back until a lost one is
    // repaired, a round trip or more, which over a 20 ms link aged commands by 60+ steps at 5 % loss. The
    // playout ring and the hold rule absorb a lost command instead.
    const auto topic = dds::topics::vehicle_command(id);
    cmd_r_.push_back(playout_steps > 0 ? dds::Topic<msg::Command>{topic.name, dds::QosProfile::Swarm}.reader(*p_)
                                       : topic.reader(*p_));
  }
  for (std::size_t i = 0; i < n_; ++i) {
    cmd_r_[i].on_data([this, i] {
      bool last_answer = false;
      {
        std::lock_guard<std::mutex> l(mu_);
        dds::SampleInfo from;
        while (auto c = cmd_r_[i].take_one(from)) {
          if (offer(slots_[i], ids_[i], *c, from, envelope_, dds::monotonic_ns()) != Offer::kAnswer)
            continue;
          if (c->step == awaited_step_ && awaiting_[i]) {
            awaiting_[i] = 0;
            if (--awaiting_left_ == 0) last_answer = true;
          }
        }
      }
      if (last_answer) cv_.notify_one();
    });
  }
  status_r_.on_data([this] {
    std::lock_guard<std::mutex> l(mu_);
    dds::SampleInfo from;
    while (auto st = status_r_.take_one(from)) {
      if (st->id >= n_total_ || local_[st->id] == kNotOurs) continue;  // not a vehicle of this shard
      const std::size_t i = local_[st->id];
      AgentSeen& a = agents_[i];
      // Pinned: another participant's status for this id (a second agent
      // with the same id, or a foreign process) changes nothing.
      if (a.writer.known() && !a.writer.same_participant(from)) continue;
      if (!a.writer.known() && st->phase == msg::AgentStatus::kFlying && from.known()) {
        a.writer = from;
        slots_[i].agent = from;
      }
      a.seen = true;
      a.phase = st->phase;
      a.note = st->note_str();
      if (st->plan_switch_ns > 0 && st->plan_id != switches_[i].first) {
        switches_[i] = {st->plan_id, st->plan_switch_ns};
        note_switch_locked(a, st->plan_id, st->plan_switch_ns);
      }
    }
  });
  status_r_.on_liveliness([this, trace](const dds::LivelinessStatus& ls) {
    if (trace)
      std::fprintf(stderr, "kairos-sim: [%.3f s] liveliness alive=%d not_alive=%d (changes %+d %+d)\n", node::uptime_s(),
                   ls.alive_count, ls.not_alive_count, ls.alive_count_change, ls.not_alive_count_change);
    {
      std::lock_guard<std::mutex> l(mu_);
      alive_writers_ = ls.alive_count;
      // Cyclone reports a dead writer as not alive; Fast DDS as one alive writer fewer.
      if (ls.not_alive_count_change > 0 || ls.alive_count_change < 0) last_loss_ns_ = dds::monotonic_ns();
    }
    cv_.notify_all();
  });
}

Transport::~Transport() {
  for (auto& r : cmd_r_) r.on_data({});
  if (status_r_) {
    status_r_.on_data({});
    status_r_.on_liveliness({});
  }
}

bool Transport::done(std::size_t i) const { return agents_[i].seen && agents_[i].phase == msg::AgentStatus::kDone; }

void Transport::await(std::uint64_t k, const std::vector<char>& awaiting) {
  awaited_step_ = k;
  awaiting_left_ = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    awaiting_[i] = k != kNoStep && awaiting[i];
    awaiting_left_ += awaiting_[i] ? 1 : 0;
  }
}

void Transport::wait(std::unique_lock<std::mutex>& l, std::int64_t timeout_ns) {
  cv_.wait_for(l, std::chrono::nanoseconds(timeout_ns));
}

void Transport::publish_swarm(std::uint64_t k, const std::vector<core::VehicleState>& truth, const std::vector<char>& live) {
  const double t = static_cast<double>(k) * dt_s_;
  for (const msg::SwarmState& m : shard_swarm(shard_, n_total_, ids_, k, t, truth, live)) swarm_w_.write(m);
}

void Transport::publish_states(std::uint64_t k, const std::vector<core::VehicleState>& measured, const std::vector<char>& to,
                               std::uint32_t plan_id) {
  const double t = static_cast<double>(k) * dt_s_;
  for (std::size_t i = 0; i < n_; ++i)
    if (to[i]) {
      msg::VehicleState m = wire::to_msg(ids_[i], k, t, measured[i], dds::monotonic_ns());
      m.plan_id = plan_id;
      state_w_[i].write(m);
      ++states_published_[i];
    }
}

void Transport::enable_target() { target_w_ = dds::topics::kTarget.writer(*p_); }

void Transport::publish_target(std::uint64_t k, double t_s, const Eigen::Vector3d& fix_w) {
  target_w_.write(wire::to_msg(0, k, t_s, fix_w, dds::monotonic_ns()));
}

std::vector<msg::Plan> Transport::take_plans() {
  std::vector<msg::Plan> out;
  while (auto pl = plan_r_.take_one()) out.push_back(*pl);
  return out;
}

void Transport::revision_input(std::uint32_t plan_id, std::int64_t input_ns) {
  std::lock_guard<std::mutex> l(mu_);
  if (revision_input_ns_.size() <= plan_id) revision_input_ns_.resize(plan_id + 1, kNever);
  revision_input_ns_[plan_id] = input_ns;
  for (std::size_t i = 0; i < n_; ++i)  // a switch reported before the input was noted
    if (switches_[i].first == plan_id) note_switch_locked(agents_[i], plan_id, switches_[i].second);
}

void Transport::note_switch_locked(AgentSeen& a, std::uint32_t plan_id, std::int64_t switch_ns) {
  if (switch_ns <= 0 || plan_id >= revision_input_ns_.size() || revision_input_ns_[plan_id] == kNever) return;
  a.latency_max_ns = std::max(a.latency_max_ns, switch_ns - revision_input_ns_[plan_id]);
}

bool Transport::drain_states(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  bool all = true;
  for (auto& w : state_w_) {
    const auto left = deadline - std::chrono::steady_clock::now();
    all = w.wait_for_acks(std::max<std::chrono::nanoseconds>(left, std::chrono::nanoseconds(0))) && all;
  }
  return all;
}

bool Transport::states_shared() const {
  for (const auto& w : state_w_)
    if (w.matched_count() > 1) return true;
  return false;
}

int Transport::start(const std::vector<core::VehicleState>& initial_all, double timeout_s, const std::atomic<bool>& stop,
                     std::vector<msg::Plan>& plans) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + std::chrono::duration<double>(timeout_s);
  auto next_swarm = t0;
  const std::vector<char> all(n_total_, 1);
  const std::size_t chunks = wire::swarm_chunks(n_total_);
  std::vector<char> have_plan(n_, 0);
  plans.assign(n_, msg::Plan{});
  for (;;) {
    if (stop.load()) return node::kExitInterrupted;
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_swarm) {
      // The planner plans from exactly these (true) initial states: the whole
      // swarm's, in chunks 0.. (every shard writes the same samples).
      for (std::size_t c = 0; c < chunks; ++c)
        swarm_w_.write(wire::to_swarm_chunk(static_cast<std::uint32_t>(c), 0, 0.0, initial_all, all));
      next_swarm += 100ms;
    }
    while (auto pl = plan_r_.take_one()) {
      if (pl->n_vehicles != n_total_) {
        std::fprintf(stderr, "kairos-sim: the plan is for %u vehicles but this sim runs --agents %zu (use the same N everywhere)\n",
                     pl->n_vehicles, n_total_);
        return node::kExitUsage;
      }
      if (pl->vehicle_id < n_total_ && local_[pl->vehicle_id] != kNotOurs) {
        plans[local_[pl->vehicle_id]] = *pl;
        have_plan[local_[pl->vehicle_id]] = 1;
      }
    }
    std::vector<std::uint32_t> no_plan, not_ready, unmatched, failed;  // vehicle ids
    std::string failed_notes;
    {
      std::lock_guard<std::mutex> l(mu_);
      for (std::size_t i = 0; i < n_; ++i) {
        if (!have_plan[i]) no_plan.push_back(ids_[i]);
        const AgentSeen& a = agents_[i];
        if (a.seen && a.phase == msg::AgentStatus::kError) {
          failed.push_back(ids_[i]);
          failed_notes += " [" + std::to_string(ids_[i]) + ": " + a.note + "]";
        } else if (!a.seen || a.phase < msg::AgentStatus::kFlying || !a.writer.known()) {
          not_ready.push_back(ids_[i]);
        }
      }
    }
    for (std::size_t i = 0; i < n_; ++i)
      if (state_w_[i].matched_count() < 1 || cmd_r_[i].matched_count() < 1) unmatched.push_back(ids_[i]);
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
          const AgentSeen& a = agents_[local_[not_ready[j]]];
          why += (j ? ", " : " ") + std::to_string(not_ready[j]) + (a.seen ? std::string(" (") + phase_name(a.phase) + ")" : " (never seen)");
        }
        why += ";";
      }
      if (!unmatched.empty()) why += " state/command topics of vehicle(s) " + id_list(unmatched) + " not matched;";
      why.pop_back();
      std::fprintf(stderr, "kairos-sim: start timeout after %.0f s on domain %d:%s (--start-timeout-s raises the bound)\n",
                   timeout_s, domain_, why.c_str());
      return node::kExitMiddleware;
    }
    plan_r_.wait_for_data(10ms);
  }
  std::lock_guard<std::mutex> l(mu_);
  alive_writers_ = status_r_.liveliness().alive_count;
  return -1;
}

}  // namespace kairos::sim_node
