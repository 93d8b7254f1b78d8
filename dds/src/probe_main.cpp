// kairos-dds-probe: a DDS writer/reader/liveliness/discovery helper for any
// message type and vendor (used by the conformance and interop suites).
// Exit codes: 0 ok, 2 middleware error, 3 usage, 4 timeout, 5 mismatch.
#include <CLI/CLI.hpp>

#include <cinttypes>
#include <cstdlib>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>
#include <time.h>
#include <unistd.h>

#include "kairos/dds/dds.hpp"
#include "kairos/dds/pattern.hpp"
#include "kairos/dds/topics.hpp"
#include "kairos/security/security.hpp"

namespace kd = kairos::dds;
using namespace std::chrono_literals;

namespace {

enum Exit { kOk = 0, kMiddleware = 2, kUsage = 3, kTimeout = 4, kMismatch = 5 };

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

std::int64_t g_main_ns = 0;

// ms since this process was exec'd (from /proc/self/stat starttime, clock-tick
// resolution, CLOCK_BOOTTIME base) — includes loading and dynamic linking.
double ms_since_exec() {
  std::ifstream f("/proc/self/stat");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto rp = s.rfind(')');
  if (rp == std::string::npos) return -1.0;
  std::istringstream is(s.substr(rp + 2));
  std::string tok;
  unsigned long long start_ticks = 0;
  for (int field = 3; is >> tok; ++field)
    if (field == 22) { start_ticks = std::stoull(tok); break; }
  const double hz = static_cast<double>(sysconf(_SC_CLK_TCK));
  timespec ts{};
  clock_gettime(CLOCK_BOOTTIME, &ts);
  const double now_s = static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
  return (now_s - static_cast<double>(start_ticks) / hz) * 1e3;
}
double ms_since_main() { return static_cast<double>(kd::monotonic_ns() - g_main_ns) * 1e-6; }

struct Args {
  std::string dds, role = "reader", type = "state", topic, qos;
  int domain = 0;
  std::uint64_t count = 1;
  int timeout_ms = 5000;
  std::uint32_t keys = 1;
  int wait_matched = 1;
  int period_us = 0;
  // A late Cyclone reader may learn of a Fast DDS writer only at its next SPDP
  // announcement (1 s): stay long enough for reliable repair to reach it.
  int linger_ms = 1500;
  int stay_ms = 0;  // reader: after the last sample
  int peers = 2;
  bool expect_all = false;
  bool handshake = false;
  bool prime = false;
  bool any_sample = false;  // reader: a live run's samples, not the test pattern
  std::uint32_t vehicle = 0;
  std::string thrust = "nan";
  std::string secure, identity = "monitor";  // DDS Security (kairos security init DIR)
};

// --prime: indices of the samples that open the reliable session, above every
// stream index (Plan carries its index in a 32-bit field).
constexpr std::uint64_t kPrimeBase = 0xFFFF0000u;

kd::QosProfile default_qos(kd::TopicType t) {
  switch (t) {
    case kd::TopicType::VehicleState: return kd::QosProfile::State;
    case kd::TopicType::Command: return kd::QosProfile::Command;
    case kd::TopicType::Plan: return kd::QosProfile::Plan;
    case kd::TopicType::SwarmState: return kd::QosProfile::Swarm;
    case kd::TopicType::AgentStatus: return kd::QosProfile::Status;
    case kd::TopicType::TargetFix: return kd::QosProfile::Stream;
  }
  return kd::QosProfile::State;
}

template <class T> int run_writer(kd::Participant& p, const Args& a, kd::QosProfile q) {
  auto w = p.create_writer<T>(a.topic, q);
  const auto timeout = std::chrono::milliseconds(a.timeout_ms);
  if (a.wait_matched > 0 && !w.wait_for_matched(a.wait_matched, timeout)) {
    std::fprintf(stderr, "probe writer: timeout waiting for %d matched reader(s) (have %d)\n", a.wait_matched,
                 w.matched_count());
    return kTimeout;
  }
  if (a.handshake) {
    // Discovery is asymmetric: this writer may see the reader long before the
    // reader sees this writer (SEDP lost on an impaired link), and a volatile
    // reader does not get what was written before *it* matched. The reader
    // says so on <topic>/ready once it has matched us; only then write.
    auto ready = p.create_reader<kd::msg::AgentStatus>(a.topic + "/ready", kd::QosProfile::Status);
    const auto end = std::chrono::steady_clock::now() + timeout;
    bool got = false;
    while (!g_stop && !got && std::chrono::steady_clock::now() < end) {
      got = ready.take_one().has_value();
      if (!got) ready.wait_for_data(100ms);
    }
    if (!got) {
      std::fprintf(stderr, "probe writer: --handshake: the reader did not report a match within %d ms\n", a.timeout_ms);
      return kTimeout;
    }
  }
  if (a.prime && kd::qos_spec(q).reliable) {
    // Open the reliable session before the stream: a Cyclone reader accepts
    // data from a non-Cyclone writer before that writer's first heartbeat, and
    // on that heartbeat skips to its lastSN, so a sample lost before it is
    // never repaired (docs/dds.md, "Reliability across vendors"). Cyclone
    // acknowledges only after a heartbeat, so once one priming sample is
    // acknowledged every later sample is covered by NACK and repair.
    bool acked = false;
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (std::uint64_t j = 0; !g_stop && !acked && std::chrono::steady_clock::now() < end; ++j) {
      w.write(kd::pattern::make<T>(kPrimeBase + j, a.keys));
      acked = w.wait_for_acks(std::min<std::chrono::nanoseconds>(1s, end - std::chrono::steady_clock::now()));
    }
    if (!acked) {
      std::fprintf(stderr, "probe writer: --prime: no acknowledgement of a priming sample within %d ms\n", a.timeout_ms);
      return kTimeout;
    }
  }
  for (std::uint64_t i = 0; i < a.count && !g_stop; ++i) {
    w.write(kd::pattern::make<T>(i, a.keys));
    if (a.period_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(a.period_us));
  }
  if (kd::qos_spec(q).reliable && !w.wait_for_acks(timeout)) {
    std::fprintf(stderr, "probe writer: timeout waiting for acknowledgements\n");
    return kTimeout;
  }
  std::printf("probe writer: wrote %" PRIu64 " samples\n", a.count);
  std::fflush(stdout);
  // A volatile reader that matched this writer only after the burst (discovery
  // is asymmetric: Fast DDS may see a Cyclone reader before that reader sees
  // it) acknowledges the burst without delivering it, as volatile durability
  // allows. On the keep-last volatile profiles (State, Command) the writer
  // therefore re-publishes the newest sample of each key while it lingers, as
  // kairos-sim re-sends an unanswered state; readers accept repeats unless
  // --expect-all.
  const kd::QosSpec spec = kd::qos_spec(q);
  const bool republish = spec.reliable && !spec.keep_all && !spec.transient_local && a.count > 0;
  const auto linger_end = std::chrono::steady_clock::now() + std::chrono::milliseconds(a.linger_ms);
  while (republish && !g_stop && std::chrono::steady_clock::now() < linger_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::uint64_t k = std::min<std::uint64_t>(a.keys, a.count);
    for (std::uint64_t i = a.count - k; i < a.count; ++i) w.write(kd::pattern::make<T>(i, a.keys));
  }
  std::this_thread::sleep_until(linger_end);
  return kOk;
}

template <class T> int run_reader(kd::Participant& p, const Args& a, kd::QosProfile q) {
  auto r = p.create_reader<T>(a.topic, q);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(a.timeout_ms);
  kd::Writer<kd::msg::AgentStatus> ready;  // --handshake: "this reader has matched the writer"
  if (a.handshake) {
    if (!r.wait_for_matched(1, deadline - std::chrono::steady_clock::now())) {
      std::fprintf(stderr, "probe reader: --handshake: no writer matched within %d ms\n", a.timeout_ms);
      return kTimeout;
    }
    ready = p.create_writer<kd::msg::AgentStatus>(a.topic + "/ready", kd::QosProfile::Status);
    ready.write(kd::pattern::make<kd::msg::AgentStatus>(0));
  }
  std::map<std::uint32_t, std::uint64_t> next;  // per key: smallest acceptable next index
  std::set<std::uint32_t> got_last;
  std::uint64_t received = 0;
  const std::uint64_t last = a.count - 1;
  const std::uint32_t keys_expected = static_cast<std::uint32_t>(std::min<std::uint64_t>(a.keys, a.count));
  bool first = true;
  while (!g_stop) {
    while (auto s = r.take_one()) {
      if (first) {
        first = false;
        std::printf("first_sample_ms=%.1f main_ms=%.1f\n", ms_since_exec(), ms_since_main());
        std::fflush(stdout);
      }
      if (a.any_sample) {
        if (++received >= a.count) break;
        continue;
      }
      const std::string bad = kd::pattern::mismatch(*s, a.keys);
      if (!bad.empty()) {
        std::fprintf(stderr, "probe reader: mismatch: %s\n", bad.c_str());
        return kMismatch;
      }
      const std::uint64_t idx = kd::pattern::index_of(*s);
      if (a.prime && idx >= kPrimeBase) continue;  // opened the session; may or may not arrive
      const std::uint32_t key = static_cast<std::uint32_t>(idx % a.keys);
      auto it = next.find(key);
      // Per instance the indices must increase (by `keys` with --expect-all);
      // without --expect-all a repeated sample is fine (writers may resend).
      const std::uint64_t expect = a.expect_all ? (it == next.end() ? key : it->second) : 0;
      if (idx >= a.count || (it != next.end() && idx + (a.expect_all ? 0 : a.keys) < it->second) ||
          (a.expect_all && idx != expect)) {
        std::fprintf(stderr, "probe reader: out of order/lost: key %u got index %" PRIu64 ", expected %s%" PRIu64 "\n",
                     key, idx, a.expect_all ? "" : ">= ", it == next.end() ? std::uint64_t{0} : it->second);
        return kMismatch;
      }
      next[key] = idx + a.keys;
      ++received;
      if (idx + a.keys > last) got_last.insert(key);
      if (got_last.size() >= keys_expected) break;
    }
    if (got_last.size() >= keys_expected || (a.any_sample && received >= a.count)) {
      std::printf("probe reader: ok, received %" PRIu64 " samples\n", received);
      std::fflush(stdout);
      // --stay-ms: keep the participant (and its acknowledgements) up until
      // the writer is done; the caller stops the reader with SIGTERM.
      const auto stay_end = std::chrono::steady_clock::now() + std::chrono::milliseconds(a.stay_ms);
      while (!g_stop && std::chrono::steady_clock::now() < stay_end) std::this_thread::sleep_for(20ms);
      return kOk;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) break;
    r.wait_for_data(std::min<std::chrono::nanoseconds>(deadline - now, 100ms));
  }
  std::fprintf(stderr, "probe reader: timeout after %d ms: received %" PRIu64 " samples, complete keys %zu/%u\n",
               a.timeout_ms, received, got_last.size(), keys_expected);
  return kTimeout;
}

// --role intruder: a participant unrelated to the run that answers every
// state of vehicle --vehicle on its command topic with thrust --thrust (the
// system tests' foreign writer). Ends 3 s after the last state (the run is
// over); exit 4 when no state came within --timeout-ms.
int run_intruder(kd::Participant& p, const Args& a) {
  char* end = nullptr;
  const double thrust = std::strtod(a.thrust.c_str(), &end);
  if (end == a.thrust.c_str() || *end != '\0') {
    std::fprintf(stderr, "kairos-dds-probe: --thrust '%s' is not a number (e.g. 0, 1e4, nan)\n", a.thrust.c_str());
    return kUsage;
  }
  auto states = kd::topics::vehicle_state(a.vehicle).reader(p);
  auto commands = kd::topics::vehicle_command(a.vehicle).writer(p);
  const std::int64_t t0 = kd::monotonic_ns();
  std::int64_t last = 0;
  std::uint64_t answered = 0;
  while (!g_stop) {
    const std::int64_t now = kd::monotonic_ns();
    if (answered == 0 && now - t0 > static_cast<std::int64_t>(a.timeout_ms) * 1'000'000) {
      std::fprintf(stderr, "kairos-dds-probe: intruder: no state of vehicle %u within %d ms\n", a.vehicle, a.timeout_ms);
      return kTimeout;
    }
    if (answered > 0 && now - last > 3'000'000'000) break;
    if (!states.wait_for_data(20ms)) continue;
    while (auto st = states.take_one()) {
      kd::msg::Command c{};
      c.id = a.vehicle;
      c.step = st->step;
      c.thrust_n = thrust;
      c.state_stamp_ns = st->stamp_ns;
      c.stamp_ns = kd::monotonic_ns();
      commands.write(c);
      ++answered;
      last = kd::monotonic_ns();
    }
  }
  std::printf("intruder: answered %" PRIu64 " states of vehicle %u with thrust %g\n", answered, a.vehicle, thrust);
  return kOk;
}

int run_alive(kd::Participant& p, const Args& a) {
  auto w = p.create_writer<kd::msg::AgentStatus>(a.topic, kd::QosProfile::Status);
  w.write(kd::pattern::make<kd::msg::AgentStatus>(0));
  if (a.wait_matched > 0 && !w.wait_for_matched(a.wait_matched, std::chrono::milliseconds(a.timeout_ms)))
    return kTimeout;
  std::printf("READY\n");
  std::fflush(stdout);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(a.timeout_ms);
  while (!g_stop && std::chrono::steady_clock::now() < deadline) {  // as kairos-agent does
    w.assert_liveliness();
    std::this_thread::sleep_for(kd::kStatusAssertPeriod);
  }
  return kOk;
}

// Discovery check: success means every one of the --peers-1 others was matched
// (writer and reader side) within --timeout-ms. Afterwards the process stays
// (up to another --timeout-ms) until all peers reported "done", so nobody leaves
// before the slowest peer has seen it; that tail does not change the result.
int run_discover(kd::Participant& p, const Args& a, kd::QosProfile q) {
  const auto t0 = std::chrono::steady_clock::now();
  auto deadline = t0 + std::chrono::milliseconds(a.timeout_ms);
  auto w = p.create_writer<kd::msg::AgentStatus>(a.topic, q);
  auto r = p.create_reader<kd::msg::AgentStatus>(a.topic, q);
  const int others = a.peers - 1;
  const auto my_id = static_cast<std::uint32_t>(getpid());
  bool done = false;
  std::set<std::uint32_t> done_peers;
  while (!g_stop && std::chrono::steady_clock::now() < deadline) {
    // Matched counts include our own writer/reader (same topic, same participant).
    if (!done && r.matched_count() >= a.peers && w.matched_count() >= a.peers) {
      done = true;
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      kd::msg::AgentStatus s;
      s.id = my_id;
      s.phase = kd::msg::AgentStatus::kDone;
      s.set_note("discovered");
      w.write(s);
      std::printf("discover matched=%d ms=%.1f\n", others, ms);
      std::fflush(stdout);
      deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(a.timeout_ms);
    }
    while (auto s = r.take_one())
      if (s->phase == kd::msg::AgentStatus::kDone) done_peers.insert(s->id);
    if (done && static_cast<int>(done_peers.size()) >= a.peers) {
      std::printf("discover: all %d peers done\n", a.peers);
      std::fflush(stdout);
      w.wait_for_acks(std::chrono::milliseconds(2000));
      std::this_thread::sleep_for(std::chrono::milliseconds(a.linger_ms));
      return kOk;
    }
    r.wait_for_data(20ms);
  }
  if (done) {
    std::fprintf(stderr, "discover: matched all %d others, but only %zu/%d peers reported done\n", others,
                 done_peers.size(), a.peers);
    return kOk;
  }
  std::fprintf(stderr, "discover: timeout after %d ms: matched readers %d writers %d (need %d incl. own)\n",
               a.timeout_ms, r.matched_count(), w.matched_count(), a.peers);
  return kTimeout;
}

template <class T> int dispatch_rw(kd::Participant& p, const Args& a, kd::QosProfile q) {
  return a.role == "writer" ? run_writer<T>(p, a, q) : run_reader<T>(p, a, q);
}

}  // namespace

int main(int argc, char** argv) {
  g_main_ns = kd::monotonic_ns();
  Args a;
  CLI::App app{"kairos-dds-probe: DDS writer/reader test helper (exit 0 ok, 2 middleware, 3 usage, 4 timeout, 5 mismatch)"};
  app.add_option("--dds", a.dds, "DDS vendor: cyclone|fastdds (default: env KAIROS_DDS, else cyclone)");
  app.add_option("--domain", a.domain, "DDS domain id 0..232");
  app.add_option("--role", a.role, "writer|reader|alive|discover|intruder")
      ->check(CLI::IsMember({"writer", "reader", "alive", "discover", "intruder"}));
  app.add_option("--vehicle", a.vehicle, "intruder: the vehicle whose states it answers (default 0)");
  app.add_option("--thrust", a.thrust, "intruder: the thrust it answers with [N] (default nan)");
  app.add_option("--secure", a.secure, "DDS Security: directory made by `kairos security init` (default: off)");
  app.add_option("--identity", a.identity, "with --secure: sim, planner, agent-<i> or monitor (default monitor)");
  app.add_option("--type", a.type, "state|command|plan|swarm|status")->check(CLI::IsMember({"state", "command", "plan", "swarm", "status"}));
  app.add_option("--count", a.count, "samples written / index of the last sample expected + 1")->check(CLI::PositiveNumber);
  app.add_option("--timeout-ms", a.timeout_ms, "overall bound of every wait [ms]")->check(CLI::PositiveNumber);
  app.add_option("--topic", a.topic, "topic name (default kairos/probe/<type>)");
  app.add_option("--qos", a.qos, "state|command|plan|swarm|status|stream (default: the type's profile)")
      ->check(CLI::IsMember({"state", "command", "plan", "swarm", "status", "stream"}));
  app.add_option("--keys", a.keys, "number of instances (key = index % keys)")->check(CLI::PositiveNumber);
  app.add_option("--wait-matched", a.wait_matched, "writer: matched readers to wait for before writing");
  app.add_option("--period-us", a.period_us, "writer: pause between samples [us]");
  app.add_option("--linger-ms", a.linger_ms, "writer/discover: stay this long after the last write [ms]");
  app.add_option("--stay-ms", a.stay_ms, "reader: after the last sample, stay this long or until SIGTERM [ms]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--peers", a.peers, "discover: total number of participants (including this one)");
  app.add_flag("--expect-all", a.expect_all, "reader: every sample, in order, none lost");
  app.add_flag("--any-sample", a.any_sample, "reader: accept any --count samples (a live run's), do not check the test pattern");
  app.add_flag("--handshake", a.handshake,
               "writer and reader: write only once the reader has matched the writer (it says so on <topic>/ready)");
  app.add_flag("--prime", a.prime,
               "writer and reader: before the stream, write priming samples until one is acknowledged (the reliable "
               "session is open); the reader ignores them");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kUsage;
  }
  if (a.prime && a.count >= kPrimeBase) {
    std::fprintf(stderr, "kairos-dds-probe: --prime needs --count < %" PRIu64 " (higher indices mark priming samples)\n",
                 kPrimeBase);
    return kUsage;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const kd::Vendor v = kd::resolve_vendor(a.dds);
    const auto t = *kd::parse_topic_type(a.type);
    if (a.role == "alive" || a.role == "discover") a.type = "status";
    if (a.topic.empty()) a.topic = std::string("kairos/probe/") + a.type;
    kd::QosProfile q = default_qos(t);
    for (auto c : {kd::QosProfile::State, kd::QosProfile::Command, kd::QosProfile::Plan, kd::QosProfile::Swarm,
                   kd::QosProfile::Status, kd::QosProfile::Stream})
      if (a.qos == kd::to_string(c)) q = c;
    kd::ParticipantOptions po{"kairos-dds-probe", {}};
    if (!a.secure.empty()) {
      try {
        po.security = kairos::security::check(a.secure, a.identity, 0);
      } catch (const kairos::security::ConfigError& e) {
        std::fprintf(stderr, "kairos-dds-probe: %s\n", e.what());
        return kUsage;
      }
    }
    auto p = kd::make_participant(v, a.domain, po);
    if (a.role == "alive") return run_alive(*p, a);
    if (a.role == "intruder") return run_intruder(*p, a);
    if (a.role == "discover") return run_discover(*p, a, q);
    switch (t) {
      case kd::TopicType::VehicleState: return dispatch_rw<kd::msg::VehicleState>(*p, a, q);
      case kd::TopicType::Command: return dispatch_rw<kd::msg::Command>(*p, a, q);
      case kd::TopicType::Plan: return dispatch_rw<kd::msg::Plan>(*p, a, q);
      case kd::TopicType::SwarmState: return dispatch_rw<kd::msg::SwarmState>(*p, a, q);
      case kd::TopicType::AgentStatus: return dispatch_rw<kd::msg::AgentStatus>(*p, a, q);
      case kd::TopicType::TargetFix: return dispatch_rw<kd::msg::TargetFix>(*p, a, q);
    }
  } catch (const kd::SecurityError& e) {
    std::fprintf(stderr, "kairos-dds-probe: %s\n", e.what());
    return kUsage;
  } catch (const kd::Error& e) {
    std::fprintf(stderr, "kairos-dds-probe: %s\n", e.what());
    const std::string m = e.what();
    return (m.rfind("unknown DDS vendor", 0) == 0 || m.rfind("invalid DDS domain", 0) == 0 ||
            m.find("is not built in") != std::string::npos)
               ? kUsage
               : kMiddleware;
  }
  return kOk;
}
