#include "agent_node.hpp"

#include <csignal>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include "kairos/dds/topics.hpp"
#include "kairos/node/common.hpp"
#include "kairos/wire/wire.hpp"

namespace kairos::agent_node {

namespace msg = dds::msg;
using namespace std::chrono_literals;

// The longest wait between two liveliness/timeout checks.
constexpr auto kPollPeriod = 50ms;

std::optional<Fault> parse_fault(const std::string& text) {
  Fault f;
  if (text.empty() || text == "none") return f;
  const auto colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  const std::string kind = text.substr(0, colon), num = text.substr(colon + 1);
  if (kind == "nan-at-step") f.kind = Fault::kNanAtStep;
  else if (kind == "hang-at-step") f.kind = Fault::kHangAtStep;
  else if (kind == "exit-at-step") f.kind = Fault::kExitAtStep;
  else if (kind == "kill-at-step") f.kind = Fault::kKillAtStep;
  else return std::nullopt;
  try {
    std::size_t used = 0;
    f.step = std::stoull(num, &used);
    if (used != num.size() || num.empty() || num[0] == '-') return std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;
  }
  return f;
}

AgentNode::AgentNode(AgentOptions o, const std::atomic<bool>& stop) : o_(std::move(o)), stop_(stop) {
  steps_ = o_.last_step;
  dds::ParticipantOptions po;
  po.name = "kairos-agent-" + std::to_string(o_.id);
  po.security = o_.security;
  p_ = dds::make_participant(o_.vendor, o_.domain, po);
  status_w_ = dds::topics::kStatus.writer(*p_);
  plan_r_ = dds::topics::kPlan.reader(*p_);
  cmd_w_ = dds::topics::vehicle_command(o_.id).writer(*p_);
  if (o_.playout_steps > 0) predictor_ = std::make_unique<DelayPredictor>(o_.playout_steps, o_.dt_s);
  // With a playout, best effort (as the sim's command reader, transport.cpp): a lost state is skipped, not
  // waited for behind a repair that takes a round trip.
  const auto state_topic = dds::topics::vehicle_state(o_.id);
  state_r_ = o_.playout_steps > 0 ? dds::Topic<msg::VehicleState>{state_topic.name, dds::QosProfile::Swarm}.reader(*p_)
                                  : state_topic.reader(*p_);
}

msg::AgentStatus AgentNode::status_msg(std::uint8_t phase, const std::string& note) const {
  msg::AgentStatus st;
  st.id = o_.id;
  st.phase = phase;
  st.step = last_step_;
  st.set_note(note);
  st.plan_id = pilot_ ? pilot_->plan_id() : 0;
  st.plan_switch_t_s = switch_t_s_;
  st.plan_switch_ns = switch_ns_;
  return st;
}

void AgentNode::write_status(const msg::AgentStatus& st) {
  status_w_.write(st);
  last_assert_ns_.store(dds::monotonic_ns());  // a write asserts a manual-liveliness writer too
}

void AgentNode::publish_status(std::uint8_t phase, const std::string& note) { write_status(status_msg(phase, note)); }

// The sim tells a dead agent from a live one by the Status writer's liveliness
// (MANUAL_BY_TOPIC, 400 ms lease; see dds.hpp): every wait of this thread
// lasts at most kPollPeriod and is followed by this.
void AgentNode::keep_alive() {
  const std::int64_t now = dds::monotonic_ns();
  if (now - last_assert_ns_.load() < std::chrono::nanoseconds(dds::kStatusAssertPeriod).count()) return;
  if (status_w_.assert_liveliness()) {
    last_assert_ns_.store(now);
    return;
  }
  // Refused by the vendor: retried at the next call (kPollPeriod at most);
  // if it keeps failing, the sim's lease names this agent lost, as for a hang.
  if (!liveliness_refused_)
    std::fprintf(stderr, "kairos-agent: vehicle %u: the middleware refused a liveliness assertion; retrying\n", o_.id);
  liveliness_refused_ = true;
}

int AgentNode::wait_plan() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o_.plan_timeout_s);
  std::uint32_t seen_n = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (stop_.load()) return node::kExitInterrupted;
    plan_r_.wait_for_data(kPollPeriod);
    keep_alive();
    while (auto pl = plan_r_.take_one()) {
      seen_n = pl->n_vehicles;
      if (pl->n_vehicles <= o_.id) {
        std::fprintf(stderr, "kairos-agent: vehicle id %u does not exist: the plan has %u vehicles (ids 0..%u)\n", o_.id,
                     pl->n_vehicles, pl->n_vehicles ? pl->n_vehicles - 1 : 0);
        publish_status(msg::AgentStatus::kError, "vehicle id does not exist in the plan");
        status_w_.wait_for_acks(500ms);
        return node::kExitUsage;
      }
      if (pl->vehicle_id == o_.id) {
        try {
          pilot_ = std::make_unique<agent::Pilot>(o_.controller, wire::from_msg(*pl), o_.replan_limits);
        } catch (const wire::WireError& e) {
          std::fprintf(stderr, "kairos-agent: bad plan for vehicle %u: %s\n", o_.id, e.what());
          publish_status(msg::AgentStatus::kError, "bad plan");
          return node::kExitMiddleware;
        }
        return -1;
      }
    }
  }
  std::fprintf(stderr, "kairos-agent: vehicle %u: no plan within %.0f s%s (is kairos-planner running on domain %d?)\n",
               o_.id, o_.plan_timeout_s, seen_n ? " (plans for other vehicles arrived)" : "", o_.domain);
  return node::kExitMiddleware;
}

// Takes without mu_ (a vendor may hold the reader's lock while it runs the
// callback, which then waits for mu_), handles under mu_.
void AgentNode::drain_states() {
  // Keep-last-1 reader: normally one sample; if several queued, the newest wins.
  std::optional<msg::VehicleState> newest;
  while (auto s = state_r_.take_one()) {
    if (s->id != o_.id) continue;
    if (!newest || s->step >= newest->step) newest = *s;
  }
  if (!newest) return;
  std::lock_guard<std::mutex> l(mu_);
  if (closed_) return;  // run() has left the loop: the main thread owns the node again
  handle(*newest);
  if (done_ || waiting_) done_cv_.notify_one();
}

std::uint32_t AgentNode::held_plan_id() const { return pending_ ? pending_->plan_id : pilot_->plan_id(); }

void AgentNode::drain_plans() {
  while (auto pl = plan_r_.take_one()) {
    if (pl->vehicle_id != o_.id) continue;
    if (pl->plan_id <= held_plan_id()) continue;  // older than, or the same as, what we have
    try {
      pending_ = wire::from_msg(*pl);
    } catch (const wire::WireError& e) {
      std::fprintf(stderr, "kairos-agent: vehicle %u: plan revision %u ignored (flying revision %u): %s\n", o_.id,
                   pl->plan_id, pilot_->plan_id(), e.what());
    }
  }
}

void AgentNode::adopt_due_plan(double t, const core::VehicleState& measured) {
  if (!pending_ || (!pending_->phases.empty() && t < pending_->phases.front().t_start_s)) return;
  plan::VehiclePlan next = std::move(*pending_);
  pending_.reset();
  const std::uint32_t id = next.plan_id;
  try {
    if (!pilot_->replan(t, measured, std::move(next))) return;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "kairos-agent: vehicle %u: plan revision %u ignored (flying revision %u): %s\n", o_.id, id,
                 pilot_->plan_id(), e.what());
    return;
  }
  switch_t_s_ = t;
  switch_ns_ = dds::monotonic_ns();
  publish_status(msg::AgentStatus::kFlying, "re-planned");
}

void AgentNode::handle(const msg::VehicleState& s) {
  first_state_ = true;
  last_state_ns_ = dds::monotonic_ns();
  if (hung_) return;
  if (has_last_ && s.step <= last_step_) {
    // The sim re-sent a state it holds no answer to (lost sample): repeat ours.
    if (s.step == last_step_) cmd_w_.write(last_cmd_);
    return;
  }
  if (o_.fault.kind == Fault::kExitAtStep && s.step >= o_.fault.step) {
    std::fprintf(stderr, "kairos-agent: vehicle %u: fault injection: exiting at step %llu\n", o_.id,
                 static_cast<unsigned long long>(s.step));
    std::fflush(stderr);
    _exit(1);
  }
  if (o_.fault.kind == Fault::kKillAtStep && s.step >= o_.fault.step) {
    std::fprintf(stderr, "kairos-agent: vehicle %u: fault injection: SIGKILL at step %llu\n", o_.id,
                 static_cast<unsigned long long>(s.step));
    std::fflush(stderr);
    raise(SIGKILL);  // the kernel kills us: no destructor, no clean DDS shutdown
  }
  if (o_.fault.kind == Fault::kHangAtStep && s.step >= o_.fault.step) {
    std::fprintf(stderr, "kairos-agent: vehicle %u: fault injection: hanging from step %llu (staying alive)\n", o_.id,
                 static_cast<unsigned long long>(s.step));
    hung_ = true;
    return;
  }
  drain_plans();
  if (s.plan_id > held_plan_id()) {
    // Lockstep re-planning: the sim stamped this step with a revision not
    // held yet. It sent the state only once it held that revision itself, so
    // the Plan sample is on its way: park the state; run() answers it when the
    // revision is in (waiting here would block the receive thread that
    // delivers the plan).
    if (!waiting_) waiting_since_ns_ = dds::monotonic_ns();
    waiting_ = s;
    return;
  }
  waiting_.reset();
  // Time from the step index, exactly as the in-process run: t = k * dt; with
  // a playout delay D the command is for step k + D, from the state predicted there.
  const double t = static_cast<double>(s.step + o_.playout_steps) * o_.dt_s;
  // Consecutive steps (lockstep): dt. Skipped steps (realtime): the elapsed sim time.
  const double dt_used =
      (!has_last_ || s.step == last_step_ + 1) ? o_.dt_s : static_cast<double>(s.step - last_step_) * o_.dt_s;
  const core::VehicleState measured = wire::from_msg(s);
  const core::VehicleState given = predictor_ ? predictor_->predict(s.step, measured) : measured;
  adopt_due_plan(t, given);
  core::Command c = pilot_->update(t, dt_used, given);
  if (predictor_) predictor_->sent(s.step, c);
  if (o_.fault.kind == Fault::kNanAtStep && s.step == o_.fault.step) {
    std::fprintf(stderr, "kairos-agent: vehicle %u: fault injection: NaN thrust at step %llu\n", o_.id,
                 static_cast<unsigned long long>(s.step));
    c.thrust_n = std::numeric_limits<double>::quiet_NaN();
  }
  last_cmd_ = wire::to_msg(o_.id, s.step, c, s.stamp_ns, dds::monotonic_ns());
  cmd_w_.write(last_cmd_);
  has_last_ = true;
  last_step_ = s.step;
  if (s.step >= steps_) done_ = true;
}

// Ready only when this side has matched the sim too. The sim starts when
// *its* writer and reader see us, but discovery is not symmetric in time: our
// reader may match seconds later on a loaded host, and the sim's first state
// would go unanswered (bench/FINDINGS.md, Fast DDS at N = 64). States
// arriving meanwhile are answered.
int AgentNode::wait_matched() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o_.plan_timeout_s);
  for (;;) {
    drain_states();
    if (state_r_.matched_count() >= 1 && cmd_w_.matched_count() >= 1) return -1;
    if (stop_.load()) return node::kExitInterrupted;
    if (std::chrono::steady_clock::now() >= deadline) {
      std::fprintf(stderr,
                   "kairos-agent: vehicle %u: plan received, but the sim's state/command topics did not match within "
                   "%.0f s (is kairos-sim running on domain %d with --agents > %u?)\n",
                   o_.id, o_.plan_timeout_s, o_.domain, o_.id);
      return node::kExitMiddleware;
    }
    state_r_.wait_for_data(10ms);
    keep_alive();
  }
}

// A state parked by handle() for a revision not yet held: waits on the plan
// reader (without mu_), takes the revision and answers the state. Lock order:
// the vendor's state-reader lock (callback) > mu_ > the plan reader and the
// command writer, so taking plans and writing under mu_ here cannot
// deadlock (the plan reader has no callback). Bounded by the idle timeout.
// Returns -1 while flying, else the exit code.
int AgentNode::answer_waiting(std::unique_lock<std::mutex>& l) {
  l.unlock();
  plan_r_.wait_for_data(5ms);
  l.lock();
  if (!waiting_) return -1;  // answered meanwhile, by a later state's handle()
  drain_plans();
  if (held_plan_id() >= waiting_->plan_id) {
    const msg::VehicleState s = *waiting_;
    waiting_.reset();
    handle(s);
    return -1;
  }
  if (stop_.load()) return node::kExitInterrupted;
  if (static_cast<double>(dds::monotonic_ns() - waiting_since_ns_) * 1e-9 > o_.idle_timeout_s) {
    std::fprintf(stderr,
                 "kairos-agent: vehicle %u: the sim's state asks for plan revision %u but only %u arrived within %.0f s "
                 "(is kairos-planner still running on domain %d?)\n",
                 o_.id, waiting_->plan_id, held_plan_id(), o_.idle_timeout_s, o_.domain);
    return node::kExitMiddleware;
  }
  return -1;
}

void AgentNode::close_flight() {
  {
    std::lock_guard<std::mutex> l(mu_);
    closed_ = true;
  }
  state_r_.on_data(nullptr);
}

int AgentNode::run() {
  publish_status(msg::AgentStatus::kWaitingPlan, "waiting for plan");
  if (const int rc = wait_plan(); rc >= 0) return rc;
  // From here each state is answered on the state reader's callback, on the
  // middleware's receive thread, in the wake-up that delivered it (a hand-off
  // to this thread would cost a second wake-up per step; bench/FINDINGS.md
  // "Fewer wake-ups per step"); handle() is short (the controller and one
  // write, a few microseconds). States that came before are drained by
  // wait_matched(). This thread keeps the liveliness, the status and the
  // timeouts; it never calls DDS while it holds mu_.
  state_r_.on_data([this] { drain_states(); });
  if (const int rc = wait_matched(); rc >= 0) {
    close_flight();
    return rc;
  }
  publish_status(msg::AgentStatus::kFlying, "ready");
  const std::int64_t ready_ns = dds::monotonic_ns();

  int rc = node::kExitOk;
  std::int64_t last_status_ns = ready_ns;
  std::unique_lock<std::mutex> l(mu_);
  for (;;) {
    if (done_) break;
    l.unlock();
    keep_alive();
    l.lock();
    if (waiting_) {
      if (const int wrc = answer_waiting(l); wrc >= 0) {
        rc = wrc;
        break;
      }
      continue;
    }
    if (stop_.load()) {
      rc = node::kExitInterrupted;
      break;
    }
    const std::int64_t now = dds::monotonic_ns();
    if (!first_state_ && static_cast<double>(now - ready_ns) * 1e-9 > o_.plan_timeout_s) {
      std::fprintf(stderr, "kairos-agent: vehicle %u: plan received but no state from kairos-sim within %.0f s\n", o_.id,
                   o_.plan_timeout_s);
      rc = node::kExitMiddleware;
      break;
    }
    if (first_state_ && static_cast<double>(now - last_state_ns_) * 1e-9 > o_.idle_timeout_s) {
      std::fprintf(stderr, "kairos-agent: vehicle %u: no state from kairos-sim for %.0f s (sim gone); stopping\n", o_.id,
                   o_.idle_timeout_s);
      rc = node::kExitMiddleware;
      break;
    }
    if (now - last_status_ns > 500'000'000) {  // progress for monitors (step = last handled)
      last_status_ns = now;
      const msg::AgentStatus st = status_msg(msg::AgentStatus::kFlying, hung_ ? "hung (fault injection)" : "flying");
      l.unlock();
      write_status(st);
      l.lock();
    }
    done_cv_.wait_for(l, kPollPeriod, [this] { return done_ || waiting_ || stop_.load(); });
  }
  l.unlock();
  close_flight();
  if (rc == node::kExitOk) {
    publish_status(msg::AgentStatus::kDone, "done");
    cmd_w_.wait_for_acks(1s);  // the last command must reach the sim before we leave
    status_w_.wait_for_acks(500ms);
  }
  return rc;
}

}  // namespace kairos::agent_node
