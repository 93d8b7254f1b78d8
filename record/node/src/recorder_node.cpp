#include "recorder_node.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>
#include <optional>
#include <variant>
#include <vector>

#include "kairos/mcap/foxglove_view.hpp"
#include "kairos/mcap/kairos_recording.hpp"
#include "kairos/node/exit_codes.hpp"
#include "kairos/passive/subscriptions.hpp"

namespace kairos::record_node {
namespace {

namespace msg = dds::msg;
using Clock = std::chrono::steady_clock;

// The topic's own QoS, except keep-all for the keep-last-1 reliable vehicle
// topics (see recorder_node.hpp): the same reliability and durability, so it
// matches the same writers, without dropping an untaken sample.
dds::QosProfile recording_qos(dds::QosProfile q) {
  return q == dds::QosProfile::State || q == dds::QosProfile::Command ? dds::QosProfile::Stream : q;
}

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000u + static_cast<std::uint64_t>(ts.tv_nsec);
}

std::uint64_t seconds_to_ns(double s) { return s > 0 ? static_cast<std::uint64_t>(std::llround(s * 1e9)) : 0; }

// The large, rare messages (a SwarmState chunk is 3.6 kB, a Plan 0.7 kB) on
// the heap, so that queuing a 1 kHz state or command copies ~0.2 kB, not 3.6.
using Sample = std::variant<msg::VehicleState, msg::Command, msg::AgentStatus, msg::TargetFix,
                            std::unique_ptr<const msg::Plan>, std::unique_ptr<const msg::SwarmState>>;
template <class T> Sample to_sample(const T& m) { return m; }
Sample to_sample(const msg::Plan& m) { return std::make_unique<const msg::Plan>(m); }
Sample to_sample(const msg::SwarmState& m) { return std::make_unique<const msg::SwarmState>(m); }
template <class T> const T& message(const T& m) { return m; }
template <class T> const T& message(const std::unique_ptr<const T>& m) { return *m; }

struct Pending {
  Sample m;
  const std::string* topic;
  std::uint64_t log_ns;
};

// Samples taken by the middleware threads, waiting for the writing thread,
// which collects them every kBatchPeriod rather than being woken per sample
// (the run's own processes share the cores). The middleware threads never
// wait for the MCAP writer, except when the queue holds kMaxQueued samples
// (the writer has fallen seconds behind): then a push waits, at most
// kFullWait, for the writer to empty it; the DDS readers meanwhile hold what
// arrives and the reliable writers repair what their sockets dropped. That
// bounds the memory (kMaxQueued * sizeof(Pending), ~5 MB, and the boxed samples) unless the writer
// stalls longer than kFullWait; such pushes are counted and reported.
// The receive time is read under the lock, so the queue is in log-time order.
constexpr std::chrono::milliseconds kBatchPeriod{20};
constexpr std::size_t kMaxQueued = 1u << 15;
constexpr std::chrono::seconds kFullWait{2};
class Inbox {
 public:
  template <class T>
  void push(const std::string* topic, const T& m) {
    std::unique_lock<std::mutex> lk(mu_);
    if (q_.size() >= kMaxQueued && !room_.wait_for(lk, kFullWait, [this] { return q_.size() < kMaxQueued; }))
      ++over_;
    q_.push_back(Pending{to_sample(m), topic, realtime_ns()});
  }
  // Moves every queued sample into `out` (cleared first).
  void take(std::vector<Pending>& out) {
    out.clear();
    {
      std::lock_guard<std::mutex> lk(mu_);
      out.swap(q_);
    }
    room_.notify_all();
  }
  // Samples queued beyond kMaxQueued (the writer stalled for kFullWait).
  std::uint64_t over() {
    std::lock_guard<std::mutex> lk(mu_);
    return over_;
  }

 private:
  std::mutex mu_;
  std::condition_variable room_;
  std::vector<Pending> q_;
  std::uint64_t over_ = 0;
};

using Subscriptions = passive::Subscriptions<Inbox>;

// Writes samples with their publish time, feeds the Foxglove view and
// learns what the samples say about the run (swarm size, step length).
class Writer {
 public:
  Writer(mcap::KairosRecording& rec, double viz_rate_hz) : rec_(rec) {
    if (viz_rate_hz > 0) {
      mcap::FoxgloveViewOptions vo;
      vo.rate_hz = viz_rate_hz;
      view_.emplace(rec.writer(), vo);
    }
  }
  void write(const Pending& p) {
    std::visit([&](const auto& s) {
      const auto& m = message(s);
      rec_.write(*p.topic, m, p.log_ns, publish_ns(m, p.log_ns));
      if (view_) {
        feed(m);
        view_->tick(p.log_ns);
      }
    }, p.m);
  }
  std::uint32_t swarm_size() const { return swarm_size_; }

 private:
  std::uint64_t publish_ns(const msg::VehicleState& m, std::uint64_t) {
    if (m.step > 0 && dt_s_ == 0.0) dt_s_ = m.t_s / static_cast<double>(m.step);
    return seconds_to_ns(m.t_s);
  }
  std::uint64_t publish_ns(const msg::Command& m, std::uint64_t log_ns) const {
    if (m.step == 0) return 0;
    return dt_s_ > 0 ? seconds_to_ns(static_cast<double>(m.step) * dt_s_) : log_ns;
  }
  std::uint64_t publish_ns(const msg::SwarmState& m, std::uint64_t) {
    if (m.n_total > swarm_size_) swarm_size_ = m.n_total;
    return seconds_to_ns(m.t_s);
  }
  std::uint64_t publish_ns(const msg::Plan& m, std::uint64_t log_ns) {
    if (m.n_vehicles > swarm_size_) swarm_size_ = m.n_vehicles;
    return log_ns;
  }
  std::uint64_t publish_ns(const msg::AgentStatus&, std::uint64_t log_ns) const { return log_ns; }
  std::uint64_t publish_ns(const msg::TargetFix& m, std::uint64_t) const { return seconds_to_ns(m.t_s); }

  void feed(const msg::VehicleState& m) { view_->state(m); }
  void feed(const msg::Command& m) { view_->command(m); }
  void feed(const msg::Plan& m) { view_->plan(m); }
  void feed(const msg::SwarmState&) {}
  void feed(const msg::AgentStatus&) {}
  void feed(const msg::TargetFix&) {}

  mcap::KairosRecording& rec_;
  std::optional<mcap::FoxgloveView> view_;
  double dt_s_ = 0.0;
  std::uint32_t swarm_size_ = 0;
};

}  // namespace

int run(const RecorderOptions& o, const std::atomic<bool>& stop) {
  mcap::WriterOptions wo;
  wo.compression = o.compression;
  mcap::KairosRecording rec(o.out, wo);  // first: a bad --out fails before DDS starts
  Writer writer(rec, o.viz_rate_hz);

  dds::ParticipantOptions po;
  po.name = "kairos-record";
  auto participant = dds::make_participant(o.vendor, o.domain, po);
  Inbox inbox;
  Subscriptions subs(*participant, inbox, recording_qos);
  subs.add_vehicles_below(o.vehicles);
  std::fprintf(stderr, "kairos-record: recording domain %d (%s), %zu topics (vehicles 0..%u), into %s\n", o.domain,
               dds::to_string(o.vendor), subs.count(), subs.vehicles() - 1, o.out.c_str());
  if (!o.ready_file.empty()) std::ofstream(o.ready_file) << "ready\n";

  const auto t0 = Clock::now();
  auto last_sample = t0;
  bool any = false;
  int code = node::kExitOk;
  std::vector<Pending> batch;
  for (;;) {
    std::this_thread::sleep_for(kBatchPeriod);
    inbox.take(batch);
    for (const Pending& p : batch) writer.write(p);
    const auto now = Clock::now();
    if (!batch.empty()) {
      any = true;
      last_sample = now;
    }
    if (writer.swarm_size() > subs.vehicles()) {
      std::fprintf(stderr, "kairos-record: the swarm has %u vehicles: subscribing ids %u..%u now, their first samples may be "
                   "missing (start with --vehicles %u)\n", writer.swarm_size(), subs.vehicles(), writer.swarm_size() - 1,
                   writer.swarm_size());
      subs.add_vehicles_below(writer.swarm_size());
    }
    const double since_start = std::chrono::duration<double>(now - t0).count();
    const double idle = std::chrono::duration<double>(now - last_sample).count();
    if (stop.load()) {
      code = node::kExitInterrupted;
      break;
    }
    if (o.duration_s > 0 && since_start >= o.duration_s) break;
    if (any && idle >= o.idle_timeout_s) {
      std::fprintf(stderr, "kairos-record: no sample for %.1f s: the run is over\n", idle);
      break;
    }
    if (!any && since_start >= o.start_timeout_s) {
      std::fprintf(stderr, "kairos-record: no kairos sample on domain %d within %.0f s (is a run on this domain and vendor? "
                   "raise --start-timeout-s)\n", o.domain, o.start_timeout_s);
      code = node::kExitMiddleware;
      break;
    }
  }
  // No sample lost on the way out: stop the callbacks, take what the readers
  // still hold, write it all, then finish the file.
  subs.detach();
  subs.take_all();
  inbox.take(batch);
  for (const Pending& p : batch) writer.write(p);
  rec.close();
  const auto& w = rec.writer();
  std::fprintf(stderr, "kairos-record: %llu messages in %u chunks, %.1f kB, in %s\n",
               static_cast<unsigned long long>(w.message_count()), w.chunk_count(),
               static_cast<double>(w.bytes_written()) / 1e3, o.out.c_str());
  if (const std::uint64_t over = inbox.over(); over > 0)
    std::fprintf(stderr, "kairos-record: the file writer fell behind: %llu samples queued beyond %zu\n",
                 static_cast<unsigned long long>(over), kMaxQueued);
  return code;
}

}  // namespace kairos::record_node
