#include "replay_player.hpp"

#include <fnmatch.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "kairos/dds/topics.hpp"
#include "kairos/mcap/kairos_cdr.hpp"
#include "kairos/mcap/kairos_cdr_read.hpp"
#include "kairos/mcap/reader.hpp"
#include "kairos/node/common.hpp"
#include "kairos/security/security.hpp"

namespace kairos::launch {
namespace {

namespace topics = dds::topics;
using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kReaderSideMargin{500};

// One replayed channel: its topic and, once opened, its writer.
class Out {
 public:
  Out(std::string topic, dds::QosProfile qos)
      : topic_(std::move(topic)), qos_(qos), reliable_(dds::qos_spec(qos).reliable),
        keep_last_(!dds::qos_spec(qos).keep_all) {}
  virtual ~Out() = default;
  virtual void decode(const std::uint8_t* data, std::size_t size) = 0;  // throws McapError
  virtual void open(dds::Participant& p) = 0;
  virtual void write(const std::uint8_t* data, std::size_t size) = 0;
  virtual int matched() const = 0;
  virtual bool wait_for_acks(std::chrono::nanoseconds t) = 0;
  virtual void assert_liveliness() = 0;

  const std::string& topic() const { return topic_; }
  bool reliable() const { return reliable_; }
  // A newer sample replaces an unacknowledged one in the writer's history.
  bool keep_last() const { return keep_last_; }
  bool is_status() const { return qos_ == dds::QosProfile::Status; }
  std::uint64_t count = 0;
  std::uint64_t first_log = UINT64_MAX, last_log = 0;  // log times of its messages [ns]

 protected:
  std::string topic_;
  dds::QosProfile qos_;
  bool reliable_, keep_last_;
};

template <class T>
class TypedOut final : public Out {
 public:
  TypedOut(const dds::Topic<T>& t, dds::QosProfile qos) : Out(t.name, qos), t_(t) {}
  void decode(const std::uint8_t* data, std::size_t size) override { mcap::from_cdr(data, size, m_); }
  void open(dds::Participant& p) override { w_ = p.create_writer<T>(topic_, qos_); }
  void write(const std::uint8_t* data, std::size_t size) override {
    mcap::from_cdr(data, size, m_);
    w_.write(m_);
  }
  int matched() const override { return w_.matched_count(); }
  bool wait_for_acks(std::chrono::nanoseconds t) override { return w_.wait_for_acks(t); }
  void assert_liveliness() override { w_.assert_liveliness(); }

 private:
  dds::Topic<T> t_;
  dds::Writer<T> w_;
  T m_{};
};

// "kairos/vehicle/<id>/<leaf>" -> id, for the canonical spelling only.
std::optional<std::uint32_t> vehicle_id(const std::string& topic, const std::string& leaf) {
  const std::string prefix = "kairos/vehicle/";
  const std::string suffix = "/" + leaf;
  if (topic.size() <= prefix.size() + suffix.size() || topic.compare(0, prefix.size(), prefix) != 0 ||
      topic.compare(topic.size() - suffix.size(), suffix.size(), suffix) != 0)
    return std::nullopt;
  const std::string digits = topic.substr(prefix.size(), topic.size() - prefix.size() - suffix.size());
  if (digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  const auto id = static_cast<std::uint32_t>(std::stoul(digits));
  if (topics::vehicle_prefix(id) + suffix != topic) return std::nullopt;  // leading zeros
  return id;
}

// The replayed channel of a kairos topic; null for any other topic. Throws
// McapError when a kairos topic carries something else than its type in cdr.
// The QoS a topic is written with: its own, except that --lossless writes the
// keep-last-1 vehicle topics (State, Command) keep-all (Stream, the same
// reliability and durability, so the same readers match): at the recorded
// rates a newer sample would otherwise replace one not yet delivered, and
// waiting for an acknowledgement per sample costs a heartbeat round each.
dds::QosProfile write_qos(dds::QosProfile q, bool lossless) {
  return lossless && (q == dds::QosProfile::State || q == dds::QosProfile::Command) ? dds::QosProfile::Stream : q;
}

template <class T>
std::unique_ptr<Out> typed(const dds::Topic<T>& t, const mcap::McapReader& r,
                           const mcap::McapReader::Channel& c, bool lossless) {
  const mcap::McapReader::Schema* s = r.schema(c.schema_id);
  if (c.message_encoding != mcap::kCdrEncoding || s == nullptr || s->name != mcap::kSchemaName<T>)
    throw mcap::McapError("channel '" + c.topic + "' carries " + (s ? "schema '" + s->name + "'" : std::string("no schema")) +
                          " in '" + c.message_encoding + "', not " + std::string(mcap::kSchemaName<T>) +
                          " in cdr: not a kairos recording");
  return std::make_unique<TypedOut<T>>(t, write_qos(t.qos, lossless));
}

std::unique_ptr<Out> out_for(const mcap::McapReader& r, const mcap::McapReader::Channel& c, bool lossless,
                             std::uint32_t& vehicles) {
  const std::string& t = c.topic;
  if (t == topics::kPlan.name) return typed(topics::kPlan, r, c, lossless);
  if (t == topics::kSwarm.name) return typed(topics::kSwarm, r, c, lossless);
  if (t == topics::kStatus.name) return typed(topics::kStatus, r, c, lossless);
  if (t == topics::kTarget.name) return typed(topics::kTarget, r, c, lossless);
  if (auto id = vehicle_id(t, "state")) {
    vehicles = std::max(vehicles, *id + 1);
    return typed(topics::vehicle_state(*id), r, c, lossless);
  }
  if (auto id = vehicle_id(t, "command")) {
    vehicles = std::max(vehicles, *id + 1);
    return typed(topics::vehicle_command(*id), r, c, lossless);
  }
  return nullptr;
}

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

struct ReplayPlan {
  std::map<mcap::ChannelId, std::unique_ptr<Out>> outs;  // replayed channels
  std::uint64_t messages = 0, skipped = 0;
  std::size_t skipped_channels = 0;
  std::uint32_t vehicles = 0;
};

// Pass 1: the whole file read and checked, every kairos payload decoded.
ReplayPlan scan(const std::string& file, bool lossless) {
  ReplayPlan p;
  mcap::McapReader r(file);
  std::map<mcap::ChannelId, bool> seen;  // channel -> replayed
  mcap::McapReader::Message m;
  while (r.next(m)) {
    auto s = seen.find(m.channel_id);
    if (s == seen.end()) {
      auto out = out_for(r, r.channel(m.channel_id), lossless, p.vehicles);
      s = seen.emplace(m.channel_id, out != nullptr).first;
      if (out) p.outs.emplace(m.channel_id, std::move(out));
      else ++p.skipped_channels;
    }
    if (!s->second) {
      ++p.skipped;
      continue;
    }
    Out& o = *p.outs.at(m.channel_id);
    try {
      o.decode(m.data, m.size);
    } catch (const mcap::McapError& e) {
      throw mcap::McapError("mcap: " + file + ": message " + std::to_string(m.sequence) + " on '" + o.topic() + "': " + e.what());
    }
    o.first_log = std::min(o.first_log, m.log_time_ns);
    o.last_log = std::max(o.last_log, m.log_time_ns);
    ++o.count;
    ++p.messages;
  }
  return p;
}

}  // namespace

int replay(const ReplayOptions& o, const std::atomic<bool>& stop) {
  ReplayPlan plan;
  try {
    plan = scan(o.file, o.lossless);
  } catch (const mcap::McapError& e) {
    std::fprintf(stderr, "kairos replay: %s\n", mcap::printable(e.what()).c_str());
    return node::kExitUsage;
  }
  if (plan.messages == 0) {
    std::fprintf(stderr, "kairos replay: %s holds no kairos samples (record one with kairos run --record or kairos-record)\n",
                 o.file.c_str());
    return node::kExitUsage;
  }

  // One participant. With --secure it has one identity (Cyclone holds one
  // per domain and process), so only the topics that identity may publish
  // are replayed.
  std::unique_ptr<dds::Participant> participant;
  try {
    node::DdsFlags f;
    f.domain = o.domain;
    f.secure = o.secure_dir;
    dds::ParticipantOptions po;
    po.name = "kairos-replay";
    if (!o.secure_dir.empty()) {
      const security::Grant g = security::grant_for(o.identity, plan.vehicles);
      for (auto it = plan.outs.begin(); it != plan.outs.end();) {
        const bool granted = std::any_of(g.publish.begin(), g.publish.end(), [&](const std::string& pattern) {
          return fnmatch(pattern.c_str(), it->second->topic().c_str(), 0) == 0;
        });
        if (granted) {
          ++it;
          continue;
        }
        plan.messages -= it->second->count;
        plan.skipped += it->second->count;
        ++plan.skipped_channels;
        it = plan.outs.erase(it);
      }
      if (plan.outs.empty()) {
        std::fprintf(stderr, "kairos replay: identity '%s' may publish none of the recorded kairos topics (sim: states and "
                     "swarm, planner: plans, agent-<i>: command i and status)\n", o.identity.c_str());
        return node::kExitUsage;
      }
      po.security = node::security_for(f, o.identity, plan.vehicles);
    }
    participant = dds::make_participant(o.vendor, o.domain, po);
    for (auto& [id, out] : plan.outs) out->open(*participant);
  } catch (const security::ConfigError& e) {
    std::fprintf(stderr, "kairos replay: %s\n", e.what());
    return node::kExitUsage;
  } catch (const dds::SecurityError& e) {
    std::fprintf(stderr, "kairos replay: %s\n", e.what());
    return node::kExitUsage;
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "kairos replay: middleware error: %s\n", e.what());
    return node::kExitMiddleware;
  }
  std::uint64_t first_log = UINT64_MAX, last_log = 0;
  for (const auto& [id, out] : plan.outs) {
    first_log = std::min(first_log, out->first_log);
    last_log = std::max(last_log, out->last_log);
  }
  const double span_s = static_cast<double>(last_log - first_log) * 1e-9;
  std::fprintf(stderr, "kairos replay: %llu samples on %zu kairos topics (%.1f s recorded) from %s onto domain %d (%s) at rate %g; "
               "%llu messages on %zu other channels skipped\n",
               static_cast<unsigned long long>(plan.messages), plan.outs.size(), span_s, o.file.c_str(), o.domain,
               dds::to_string(o.vendor), o.rate, static_cast<unsigned long long>(plan.skipped), plan.skipped_channels);

  std::vector<Out*> status;
  for (auto& [id, out] : plan.outs)
    if (out->is_status()) status.push_back(out.get());
  auto last_assert = Clock::now();
  // Sleeps until `due` in short steps: stops on a signal, and keeps the
  // status writer alive (its QoS has a 400 ms manual liveliness lease).
  auto wait_until = [&](Clock::time_point due) {
    for (;;) {
      if (stop.load()) return false;
      const auto now = Clock::now();
      if (now - last_assert >= dds::kStatusAssertPeriod) {
        for (Out* s : status) s->assert_liveliness();
        last_assert = now;
      }
      if (now >= due) return true;
      std::this_thread::sleep_for(std::min<Clock::duration>(due - now, std::chrono::milliseconds(20)));
    }
  };

  try {
    if (o.wait_readers > 0) {
      const auto deadline = Clock::now() + seconds(o.match_timeout_s);
      for (auto& [id, out] : plan.outs) {
        while (out->matched() < o.wait_readers) {
          if (Clock::now() >= deadline) {
            std::fprintf(stderr, "kairos replay: '%s' has %d of the %d readers --wait-readers asks for after %.0f s "
                         "(is the reader on domain %d with %s? raise --match-timeout-s)\n", out->topic().c_str(),
                         out->matched(), o.wait_readers, o.match_timeout_s, o.domain, dds::to_string(o.vendor));
            return node::kExitMiddleware;
          }
          if (!wait_until(Clock::now() + std::chrono::milliseconds(10))) return node::kExitInterrupted;
        }
      }
      // Matching is seen from the writer's side; the readers learn of the
      // writers on their own, and a best-effort sample that arrives before
      // they do is dropped. The writers were announced together, so a short
      // margin covers it.
      if (!wait_until(Clock::now() + kReaderSideMargin)) return node::kExitInterrupted;
    }

    mcap::McapReader r(o.file);
    mcap::McapReader::Message m;
    bool first = true;
    std::uint64_t prev_log = 0, shortened = 0;
    const auto t0 = Clock::now();
    auto due = t0;
    while (r.next(m)) {
      auto it = plan.outs.find(m.channel_id);
      if (it == plan.outs.end()) continue;
      Out& out = *it->second;
      if (!first && m.log_time_ns > prev_log) {
        double gap_s = static_cast<double>(m.log_time_ns - prev_log) * 1e-9 / o.rate;
        if (gap_s > o.max_gap_s) {
          gap_s = o.max_gap_s;
          ++shortened;
        }
        due += std::chrono::duration_cast<Clock::duration>(seconds(gap_s));
      }
      if (first || m.log_time_ns > prev_log) prev_log = m.log_time_ns;
      first = false;
      if (!wait_until(due)) {
        std::fprintf(stderr, "kairos replay: interrupted\n");
        return node::kExitInterrupted;
      }
      if (o.lossless) {
        // Reliable keep-last: the previous sample is delivered before this one
        // replaces it. Best effort: every reliable sample so far is delivered,
        // so the readers have drained their receive buffers and this one,
        // which nobody resends, finds room there.
        Out* late = nullptr;
        if (!out.reliable()) {
          for (auto& [id, w] : plan.outs)
            if (w->reliable() && !w->wait_for_acks(seconds(o.ack_timeout_s))) late = w.get();
        } else if (out.keep_last() && !out.wait_for_acks(seconds(o.ack_timeout_s))) {
          late = &out;
        }
        if (late != nullptr) {
          std::fprintf(stderr, "kairos replay: --lossless: a reader of '%s' did not acknowledge within %.0f s (a reader "
                       "stalled or left; raise --ack-timeout-s)\n", late->topic().c_str(), o.ack_timeout_s);
          return node::kExitMiddleware;
        }
      }
      out.write(m.data, m.size);
    }
    // The tail reaches every matched reliable reader before the writers go.
    int unacked = 0;
    for (auto& [id, out] : plan.outs)
      if (out->reliable() && !out->wait_for_acks(seconds(o.ack_timeout_s))) ++unacked;
    const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::fprintf(stderr, "kairos replay: %llu samples written in %.2f s%s\n", static_cast<unsigned long long>(plan.messages),
                 wall_s, shortened ? (" (" + std::to_string(shortened) + " gaps shortened to --max-gap-s)").c_str() : "");
    if (unacked > 0) {
      std::fprintf(stderr, "kairos replay: %d topics not acknowledged by every reader within %.0f s%s\n", unacked,
                   o.ack_timeout_s, o.lossless ? "" : " (their last samples may be missing there)");
      if (o.lossless) return node::kExitMiddleware;
    }
  } catch (const mcap::McapError& e) {
    std::fprintf(stderr, "kairos replay: %s (did the file change while replaying?)\n", mcap::printable(e.what()).c_str());
    return node::kExitUsage;
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "kairos replay: middleware error: %s\n", e.what());
    return node::kExitMiddleware;
  }
  return node::kExitOk;
}

int replay_main(int argc, char** argv) {
  CLI::App app{"kairos replay: republish the kairos samples of an MCAP recording onto DDS with their recorded timing",
               "kairos replay"};
  ReplayOptions o;
  node::DdsFlags f;
  app.add_option("file", o.file, "MCAP file (kairos run --record's run.mcap, or kairos-record's)")->required();
  node::add_dds_flags(app, f);
  app.get_option("--domain")->required();
  app.add_option("--rate", o.rate, "recorded seconds per wall second (default 1; 10: ten times faster)")
      ->check(node::finite_positive());
  app.add_option("--max-gap-s", o.max_gap_s, "longest wait between two samples after scaling [s] (default 10)")
      ->check(node::finite_positive());
  app.add_option("--wait-readers", o.wait_readers, "before the first sample, wait until every replayed topic has this "
                 "many readers (default 0: start at once)")->check(CLI::Range(0, 100000));
  app.add_option("--match-timeout-s", o.match_timeout_s, "bound on --wait-readers [s] (default 30; then exit 2)")
      ->check(node::finite_positive());
  app.add_flag("--lossless", o.lossless, "no sample lost to a slow reliable reader: states and commands written keep-all, "
               "a plan or status sample once its predecessor is acknowledged, a swarm sample once every reliable one before it is (the timing stretches instead)");
  app.add_option("--ack-timeout-s", o.ack_timeout_s, "bound on each acknowledgement wait [s] (default 10)")
      ->check(node::finite_positive());
  app.add_option("--identity", o.identity, "with --secure: the identity of DIR to publish as (sim, planner, agent-<i>); "
                 "only its topics are replayed (one kairos replay per identity for more)");
  if (const int rc = node::parse_cli(app, argc, argv); rc >= 0) return rc;
  if (f.secure.empty() != o.identity.empty()) {
    std::fprintf(stderr, "kairos replay: %s\n", f.secure.empty() ? "--identity is for --secure DIR (drop it, or add --secure)"
                 : "--secure needs --identity sim|planner|agent-<i>: the topics of one identity are replayed per process");
    return node::kExitUsage;
  }
  const auto& stop = node::install_stop_handlers();
  try {
    o.vendor = dds::resolve_vendor(f.dds);
  } catch (const dds::Error& e) {
    std::fprintf(stderr, "kairos replay: %s\n", e.what());
    return node::kExitUsage;
  }
  o.domain = f.domain;
  o.secure_dir = f.secure;
  return replay(o, stop);
}

}  // namespace kairos::launch
