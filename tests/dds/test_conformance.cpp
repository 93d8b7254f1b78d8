// DDS conformance suite: compiled once, run once per vendor (env KAIROS_DDS;
// ctest registers dds.conformance.<vendor>). Real DDS participants, helper
// processes (kairos-dds-probe) for the cross-process cases; every wait bounded.
// Each test uses its own domain id: KAIROS_DDS_TEST_DOMAIN_BASE + offset.
#include <gtest/gtest.h>

#include <dirent.h>

#include <algorithm>
#include <atomic>
#include <cinttypes>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "child.hpp"
#include "kairos/dds/dds.hpp"
#include "kairos/dds/pattern.hpp"

namespace kd = kairos::dds;
using kairos::dds::test::Child;
using namespace std::chrono_literals;

namespace {

kd::Vendor vendor() { return kd::resolve_vendor(""); }
std::string vendor_name() { return kd::to_string(vendor()); }

int domain(int offset) {
  const char* b = std::getenv("KAIROS_DDS_TEST_DOMAIN_BASE");
  const int base = b ? std::atoi(b) : (vendor() == kd::Vendor::Cyclone ? 10 : 30);
  return base + offset;
}

std::string probe() {
  const char* p = std::getenv("KAIROS_DDS_PROBE");
  return p ? p : KAIROS_DDS_PROBE_PATH;
}

std::vector<std::string> probe_args(int dom, std::vector<std::string> extra) {
  std::vector<std::string> a{probe(), "--dds", vendor_name(), "--domain", std::to_string(dom)};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

double field_value(const std::string& line, const std::string& key) {
  const auto p = line.find(key + "=");
  if (p == std::string::npos) return -1.0;
  return std::atof(line.c_str() + p + key.size() + 1);
}

template <class T> void roundtrip_one(kd::Participant& pw, kd::Participant& pr, const std::string& topic,
                                      kd::QosProfile q, const T& sample) {
  auto r = pr.create_reader<T>(topic, q);
  auto w = pw.create_writer<T>(topic, q);
  ASSERT_TRUE(w.wait_for_matched(1, 5s)) << topic;
  ASSERT_TRUE(r.wait_for_matched(1, 5s)) << topic;
  // Best effort may drop; resend until the reader has it (bounded).
  std::optional<T> got;
  for (int attempt = 0; attempt < 50 && !got; ++attempt) {
    w.write(sample);
    if (r.wait_for_data(100ms)) got = r.take_one();
    if (kd::qos_spec(q).reliable) {
      if (!got && r.wait_for_data(2s)) got = r.take_one();
      break;
    }
  }
  ASSERT_TRUE(got.has_value()) << "no sample on " << topic;
  EXPECT_TRUE(*got == sample) << "field mismatch on " << topic;
}

}  // namespace

TEST(Vendor, ResolveAndErrors) {
  EXPECT_NO_THROW(vendor());
  try {
    kd::resolve_vendor("foo");
    FAIL() << "no throw";
  } catch (const kd::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("unknown DDS vendor 'foo': available: cyclone"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  EXPECT_THROW(kd::make_participant(vendor(), 233), kd::Error);
  EXPECT_THROW(kd::make_participant(vendor(), -1), kd::Error);
  EXPECT_EQ(std::string(kd::type_name(kd::TopicType::VehicleState)), "kairos::msg::VehicleState");
}

// 1. Every message type round-trips field for field (in-process, two participants).
TEST(Conformance, RoundTripAllTypes) {
  const int d = domain(0);
  auto pw = kd::make_participant(vendor(), d, {"rt-writer"});
  auto pr = kd::make_participant(vendor(), d, {"rt-reader"});
  EXPECT_EQ(pw->vendor(), vendor());
  EXPECT_EQ(pw->domain_id(), d);
  using P = kd::QosProfile;
  for (std::uint64_t idx : {3ull, 1234567ull}) {
    SCOPED_TRACE(idx);
    const std::string sfx = "/" + std::to_string(idx);
    roundtrip_one(*pw, *pr, "rt/state" + sfx, P::State, kd::pattern::make<kd::msg::VehicleState>(idx, 7));
    roundtrip_one(*pw, *pr, "rt/command" + sfx, P::Command, kd::pattern::make<kd::msg::Command>(idx, 7));
    roundtrip_one(*pw, *pr, "rt/plan" + sfx, P::Plan, kd::pattern::make<kd::msg::Plan>(idx, 7));
    roundtrip_one(*pw, *pr, "rt/swarm" + sfx, P::Swarm, kd::pattern::make<kd::msg::SwarmState>(idx, 7));
    roundtrip_one(*pw, *pr, "rt/status" + sfx, P::Status, kd::pattern::make<kd::msg::AgentStatus>(idx, 7));
  }
  // Extremes: integer limits, signed zero, infinities, denormals, full char array.
  kd::msg::VehicleState s = kd::pattern::make<kd::msg::VehicleState>(9);
  s.id = std::numeric_limits<std::uint32_t>::max();
  s.step = std::numeric_limits<std::uint64_t>::max();
  s.stamp_ns = std::numeric_limits<std::int64_t>::min();
  s.p_w = {-0.0, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  s.v_w = {std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
           std::numeric_limits<double>::lowest()};
  roundtrip_one(*pw, *pr, "rt/state/extreme", P::Stream, s);
  kd::msg::AgentStatus st = kd::pattern::make<kd::msg::AgentStatus>(5);
  for (std::size_t i = 0; i < st.note.size(); ++i) st.note[i] = static_cast<char>(33 + i);  // no NUL at all
  st.phase = 255;
  st.health_flags = 0xdeadbeefu;
  roundtrip_one(*pw, *pr, "rt/status/extreme", P::Stream, st);
  kd::msg::Plan pl = kd::pattern::make<kd::msg::Plan>(11);
  pl.n_phases = 255;
  roundtrip_one(*pw, *pr, "rt/plan/extreme", P::Stream, pl);
}

// 1b. Cross-process: the probe writes 20 samples of every type, we validate them.
TEST(Conformance, RoundTripAcrossProcesses) {
  const int d = domain(8);
  auto p = kd::make_participant(vendor(), d);
  for (const std::string t : {"state", "command", "plan", "swarm", "status"}) {
    SCOPED_TRACE(t);
    Child writer(probe_args(d, {"--role", "writer", "--type", t, "--qos", "stream", "--count", "20", "--keys", "3",
                                "--timeout-ms", "8000", "--linger-ms", "100"}));
    // Reader here, in this process: validate with the pattern.
    std::size_t n = 0;
    std::string bad;
    std::map<std::uint64_t, std::uint64_t> next_of_key;  // take() returns instance by instance
    auto check = [&](auto reader) {
      ASSERT_TRUE(reader.wait_for_matched(1, 8s));
      const auto deadline = std::chrono::steady_clock::now() + 8s;
      while (n < 20 && std::chrono::steady_clock::now() < deadline) {
        reader.wait_for_data(100ms);
        while (auto s = reader.take_one()) {
          const std::uint64_t idx = kd::pattern::index_of(*s);
          auto& nx = next_of_key.try_emplace(idx % 3, idx % 3).first->second;
          if (idx != nx) bad = "out of order: index " + std::to_string(idx) + " expected " + std::to_string(nx);
          nx = idx + 3;
          const auto m = kd::pattern::mismatch(*s, 3);
          if (!m.empty()) bad = m;
          ++n;
        }
      }
    };
    const std::string topic = "kairos/probe/" + t;
    if (t == "state") check(p->create_reader<kd::msg::VehicleState>(topic, kd::QosProfile::Stream));
    if (t == "command") check(p->create_reader<kd::msg::Command>(topic, kd::QosProfile::Stream));
    if (t == "plan") check(p->create_reader<kd::msg::Plan>(topic, kd::QosProfile::Stream));
    if (t == "swarm") check(p->create_reader<kd::msg::SwarmState>(topic, kd::QosProfile::Stream));
    if (t == "status") check(p->create_reader<kd::msg::AgentStatus>(topic, kd::QosProfile::Stream));
    EXPECT_EQ(n, 20u);
    EXPECT_EQ(bad, "");
    EXPECT_EQ(writer.wait(10s), std::optional<int>(0)) << writer.output();
  }
}

// 2. 10 000 reliable samples (Stream profile: reliable keep-all; the Command
// profile is keep-last 1 and may legitimately replace unread samples) arrive
// in order, none lost; writer in a helper process.
TEST(Conformance, Reliable10kInOrder) {
  const int d = domain(1);
  auto p = kd::make_participant(vendor(), d);
  auto r = p->create_reader<kd::msg::Command>("kairos/probe/command", kd::QosProfile::Stream);
  Child writer(probe_args(d, {"--role", "writer", "--type", "command", "--qos", "stream", "--count", "10000",
                              "--timeout-ms", "20000", "--linger-ms", "100"}));
  const auto t0 = std::chrono::steady_clock::now();
  const auto deadline = t0 + 25s;
  std::uint64_t n = 0;
  std::string bad;
  while (n < 10000 && std::chrono::steady_clock::now() < deadline) {
    r.wait_for_data(100ms);
    while (auto s = r.take_one()) {
      if (kd::pattern::index_of(*s) != n && bad.empty())
        bad = "sample " + std::to_string(n) + " has index " + std::to_string(kd::pattern::index_of(*s));
      const auto m = kd::pattern::mismatch(*s);
      if (!m.empty() && bad.empty()) bad = m;
      ++n;
    }
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[%s] 10000 reliable samples: received %" PRIu64 " in %.0f ms (incl. discovery)\n",
              vendor_name().c_str(), n, ms);
  EXPECT_EQ(n, 10000u);
  EXPECT_EQ(bad, "");
  EXPECT_EQ(writer.wait(10s), std::optional<int>(0)) << writer.output();
  EXPECT_FALSE(r.take_one().has_value()) << "more than 10000 samples";
}

// 3. A late reader gets the transient-local plan of every vehicle (latest revision).
TEST(Conformance, LateReaderGetsTransientLocalPlan) {
  const int d = domain(2);
  // The writer publishes 3 revisions for 5 vehicles (indices 0..14, key = index % 5)
  // with nobody listening, then stays alive.
  Child writer(probe_args(d, {"--role", "writer", "--type", "plan", "--count", "15", "--keys", "5",
                              "--wait-matched", "0", "--timeout-ms", "10000", "--linger-ms", "10000"}));
  ASSERT_TRUE(writer.wait_line("probe writer: wrote", 10s)) << writer.output();
  std::this_thread::sleep_for(200ms);
  auto p = kd::make_participant(vendor(), d);
  auto r = p->create_reader<kd::msg::Plan>("kairos/probe/plan", kd::QosProfile::Plan);
  std::map<std::uint32_t, kd::msg::Plan> got;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (got.size() < 5 && std::chrono::steady_clock::now() < deadline) {
    r.wait_for_data(100ms);
    while (auto s = r.take_one()) {
      EXPECT_EQ(kd::pattern::mismatch(*s, 5), "");
      got[s->vehicle_id] = *s;
    }
  }
  ASSERT_EQ(got.size(), 5u);
  for (std::uint32_t v = 0; v < 5; ++v) EXPECT_EQ(got[v].plan_id, 10 + v) << "vehicle " << v;
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(r.take_one().has_value()) << "more than one plan per vehicle";
}

// 4. Keep-last depth 1 holds per instance: 5 samples written quickly per key,
// the reader (matched, reading later) sees only the last of each instance.
TEST(Conformance, KeepLastDepthPerInstance) {
  const int d = domain(3);
  auto pw = kd::make_participant(vendor(), d);
  auto pr = kd::make_participant(vendor(), d);
  for (auto q : {kd::QosProfile::State, kd::QosProfile::Command}) {
    SCOPED_TRACE(kd::to_string(q));
    const std::string topic = std::string("keeplast/") + kd::to_string(q);
    auto r = pr->create_reader<kd::msg::VehicleState>(topic, q);
    auto w = pw->create_writer<kd::msg::VehicleState>(topic, q);
    ASSERT_TRUE(w.wait_for_matched(1, 5s));
    for (std::uint64_t i = 0; i < 15; ++i) w.write(kd::pattern::make<kd::msg::VehicleState>(i, 3));
    ASSERT_TRUE(w.wait_for_acks(5s));
    std::this_thread::sleep_for(50ms);
    std::vector<kd::msg::VehicleState> got;
    r.take(got);
    ASSERT_EQ(got.size(), 3u);
    std::set<std::uint64_t> idx;
    for (auto& s : got) idx.insert(s.step);
    EXPECT_EQ(idx, (std::set<std::uint64_t>{12, 13, 14}));
  }
  // Transient local keep-last 1: a reader created after 5 writes sees only the last.
  auto w = pw->create_writer<kd::msg::Plan>("keeplast/plan", kd::QosProfile::Plan);
  for (std::uint64_t i = 0; i < 5; ++i) w.write(kd::pattern::make<kd::msg::Plan>(i * 2, 2));  // key 0
  auto r = pr->create_reader<kd::msg::Plan>("keeplast/plan", kd::QosProfile::Plan);
  ASSERT_TRUE(r.wait_for_data(5s));
  std::this_thread::sleep_for(100ms);
  std::vector<kd::msg::Plan> got;
  r.take(got);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].plan_id, 8u);
}

// 5. A writer process killed with SIGKILL is seen as not alive within 1 s, and
//    a live one that asserts every kStatusAssertPeriod is never reported lost.
TEST(Conformance, KilledWriterNotAliveWithin1s) {
  const int d = domain(4);
  auto p = kd::make_participant(vendor(), d);
  auto r = p->create_reader<kd::msg::AgentStatus>("kairos/probe/status", kd::QosProfile::Status);
  std::mutex mu;
  std::vector<std::pair<std::int64_t, kd::LivelinessStatus>> events;
  r.on_liveliness([&](const kd::LivelinessStatus& s) {
    std::lock_guard<std::mutex> lock(mu);
    events.emplace_back(kd::monotonic_ns(), s);
  });
  std::vector<double> detect_ms;
  for (int round = 0; round < 3; ++round) {
    Child alive(probe_args(d, {"--role", "alive", "--timeout-ms", "20000"}));
    ASSERT_TRUE(alive.wait_line("READY", 10s)) << alive.output();
    ASSERT_TRUE(kd::wait_until([&] { return r.alive_writers() == 1; }, 5s)) << "writer never alive";
    // Its status sample (transient local, may trail the liveliness change).
    ASSERT_TRUE(kd::wait_until([&] { return r.take_one().has_value(); }, 3s)) << "no status sample";
    {
      std::lock_guard<std::mutex> lock(mu);
      events.clear();
    }
    if (round == 0) {  // three leases of asserting only (no writes): still alive throughout
      std::this_thread::sleep_for(1200ms);
      std::lock_guard<std::mutex> lock(mu);
      for (auto& e : events) EXPECT_GT(e.second.alive_count, 0) << "live, asserting writer reported not alive";
      EXPECT_EQ(r.alive_writers(), 1);
      events.clear();
    }
    const std::int64_t t_kill = kd::monotonic_ns();
    alive.kill(SIGKILL);
    const bool lost = kd::wait_until([&] { return r.alive_writers() == 0; }, 3s);
    const std::int64_t t_poll = kd::monotonic_ns();
    ASSERT_TRUE(lost) << "killed writer still alive after 3 s";
    // Prefer the callback's timestamp (the listener path), else the poll.
    std::int64_t t_detect = t_poll;
    {
      std::lock_guard<std::mutex> lock(mu);
      for (auto& e : events)
        if (e.second.alive_count == 0) {
          t_detect = e.first;
          break;
        }
    }
    const double ms = static_cast<double>(t_detect - t_kill) * 1e-6;
    detect_ms.push_back(ms);
    std::printf("[%s] SIGKILLed writer seen not alive after %.0f ms (liveliness callback %s)\n",
                vendor_name().c_str(), ms, t_detect != t_poll ? "fired" : "not seen, polled");
    EXPECT_LT(ms, 1000.0);
    EXPECT_EQ(alive.wait(2s), std::optional<int>(128 + SIGKILL));
  }
  std::printf("[%s] liveliness detection: max %.0f ms over %zu kills\n", vendor_name().c_str(),
              *std::max_element(detect_ms.begin(), detect_ms.end()), detect_ms.size());
  r.on_liveliness({});
}

// 6. A clean shutdown leaves nothing in /dev/shm. Entries created meanwhile by
// other tests running in parallel are told apart: a leak is a new entry that
// no live process has open or mapped.
namespace {
std::set<std::string> shm_listing() {
  std::set<std::string> s;
  if (DIR* d = opendir("/dev/shm")) {
    while (dirent* e = readdir(d))
      if (std::string(e->d_name) != "." && std::string(e->d_name) != "..") s.insert(e->d_name);
    closedir(d);
  }
  return s;
}
bool shm_in_use(const std::string& name) {
  const std::string path = "/dev/shm/" + name;
  DIR* proc = opendir("/proc");
  if (!proc) return false;
  bool used = false;
  while (dirent* e = readdir(proc)) {
    if (!std::isdigit(static_cast<unsigned char>(e->d_name[0]))) continue;
    std::ifstream maps(std::string("/proc/") + e->d_name + "/maps");
    std::string line;
    while (std::getline(maps, line))
      if (line.find(path) != std::string::npos) used = true;
    const std::string fddir = std::string("/proc/") + e->d_name + "/fd";
    if (DIR* fds = opendir(fddir.c_str())) {
      while (dirent* f = readdir(fds)) {
        char buf[512];
        const ssize_t n = readlink((fddir + "/" + f->d_name).c_str(), buf, sizeof buf - 1);
        if (n > 0 && std::string(buf, static_cast<std::size_t>(n)) == path) used = true;
      }
      closedir(fds);
    }
    if (used) break;
  }
  closedir(proc);
  return used;
}
}  // namespace

TEST(Conformance, CleanShutdownLeavesNoShm) {
  const int d = domain(5);
  const auto before = shm_listing();
  {
    Child reader(probe_args(d, {"--role", "reader", "--type", "swarm", "--qos", "stream", "--count", "50",
                                "--expect-all", "--timeout-ms", "8000"}));
    Child writer(probe_args(d, {"--role", "writer", "--type", "swarm", "--qos", "stream", "--count", "50",
                                "--timeout-ms", "8000", "--linger-ms", "50"}));
    {
      auto p = kd::make_participant(vendor(), d);
      auto w = p->create_writer<kd::msg::VehicleState>("shm/state", kd::QosProfile::State);
      auto r = p->create_reader<kd::msg::VehicleState>("shm/state", kd::QosProfile::State);
      w.write(kd::pattern::make<kd::msg::VehicleState>(1));
      ASSERT_TRUE(r.wait_for_data(5s));
    }
    EXPECT_EQ(reader.wait(10s), std::optional<int>(0)) << reader.output();
    EXPECT_EQ(writer.wait(10s), std::optional<int>(0)) << writer.output();
  }
  std::this_thread::sleep_for(200ms);
  std::vector<std::string> leaked;
  for (const auto& n : shm_listing())
    if (!before.count(n) && !shm_in_use(n)) leaked.push_back(n);
  std::string list;
  for (auto& n : leaked) list += n + " ";
  EXPECT_TRUE(leaked.empty()) << "left in /dev/shm: " << list;
}

// 7. 64 participants (separate processes) on one host and domain all discover each
// other, each within 30 s of its own start (8-14 s on an idle 2-CPU host; the
// work grows as N^2 and the test runs RUN_SERIAL, but other load still slows it).
//
// Fast DDS 2.9 as Debian builds it (assertions on) may abort a participant
// while its peers leave: a race between a remote participant's lease timer
// and the removal of that participant (docs/dds.md, "Reliability across
// vendors"; tests/dds/repro/discovery64.sh). A probe that had already matched
// all others (the property under test) and then died of exactly that
// assertion is reported as a vendor failure and not counted; any other exit
// fails the test.
namespace {
bool fastdds_lease_race_abort(const Child& k, std::optional<int> rc) {
  if (vendor() != kd::Vendor::FastDds || rc != std::optional<int>(128 + SIGABRT)) return false;
  const std::string out = k.output();
  return out.find("discover matched=") != std::string::npos &&
         out.find("check_remote_participant_liveliness") != std::string::npos &&
         out.find("Assertion `GUID_t::unknown() != remote_participant->m_guid' failed") != std::string::npos;
}
}  // namespace

TEST(Conformance, SixtyFourParticipantsDiscover) {
  const int d = domain(6);
  constexpr int kN = 64;
  std::vector<std::unique_ptr<Child>> kids;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kN; ++i) {
    // Through sh so that stderr (where an assertion is printed) joins stdout.
    std::vector<std::string> argv{"/bin/sh", "-c", "exec \"$0\" \"$@\" 2>&1"};
    const auto probe = probe_args(
        d, {"--role", "discover", "--peers", std::to_string(kN), "--timeout-ms", "30000", "--linger-ms", "200"});
    argv.insert(argv.end(), probe.begin(), probe.end());
    kids.push_back(std::make_unique<Child>(argv));
  }
  int ok = 0, vendor_aborts = 0;
  double max_ms = 0.0;
  std::string failures;
  for (auto& k : kids) {
    const auto line = k->wait_line("discover", 40s);
    if (line) max_ms = std::max(max_ms, field_value(*line, "ms"));
  }
  const double all_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  for (auto& k : kids) {
    const auto rc = k->wait(70s);
    if (rc == std::optional<int>(0)) {
      ++ok;
    } else if (fastdds_lease_race_abort(*k, rc)) {
      ++vendor_aborts;
      std::printf("[%s] pid %d matched all others, then aborted in Fast DDS's lease check "
                  "(vendor race, docs/dds.md)\n", vendor_name().c_str(), static_cast<int>(k->pid()));
    } else {
      failures += "pid " + std::to_string(k->pid()) + " rc " + (rc ? std::to_string(*rc) : "hung") + ": " +
                  k->output().substr(k->output().size() > 300 ? k->output().size() - 300 : 0) + "; ";
    }
  }
  std::printf("[%s] %d participants: %d saw all %d others and exited cleanly, %d saw all and then hit the "
              "Fast DDS lease-check assertion; slowest participant %.0f ms after its start, "
              "all done %.0f ms after the first spawn\n",
              vendor_name().c_str(), kN, ok, kN - 1, vendor_aborts, max_ms, all_ms);
  EXPECT_EQ(ok + vendor_aborts, kN) << failures;
}

// 8. Same-vendor time from process start to first sample <= 200 ms.
TEST(Conformance, StartToFirstSampleUnder200ms) {
  const int d = domain(7);
  auto p = kd::make_participant(vendor(), d);
  auto w = p->create_writer<kd::msg::VehicleState>("kairos/probe/state", kd::QosProfile::State);
  std::atomic<bool> stop{false};
  std::thread pub([&] {
    const auto s = kd::pattern::make<kd::msg::VehicleState>(0);
    while (!stop) {
      w.write(s);
      std::this_thread::sleep_for(1ms);
    }
  });
  std::vector<double> ms;
  for (int i = 0; i < 5; ++i) {
    Child reader(probe_args(d, {"--role", "reader", "--type", "state", "--count", "1", "--timeout-ms", "5000"}));
    const auto line = reader.wait_line("first_sample_ms", 6s);
    EXPECT_EQ(reader.wait(6s), std::optional<int>(0)) << reader.output();
    if (line) {
      ms.push_back(field_value(*line, "first_sample_ms"));
      std::printf("[%s] start to first sample: %s\n", vendor_name().c_str(), line->c_str());
    }
  }
  stop = true;
  pub.join();
  ASSERT_EQ(ms.size(), 5u);
  std::sort(ms.begin(), ms.end());
  std::printf("[%s] start to first sample [ms since exec]: min %.1f median %.1f max %.1f\n", vendor_name().c_str(),
              ms.front(), ms[2], ms.back());
  EXPECT_LE(ms[2], 200.0) << "median over 5 runs";
}

// Listener path: on_data fires on the middleware thread and can take there;
// wait_for_data returns false on timeout; matched counts on both sides.
TEST(Conformance, OnDataListenerAndTimeouts) {
  const int d = domain(9);
  auto pw = kd::make_participant(vendor(), d);
  auto pr = kd::make_participant(vendor(), d);
  auto r = pr->create_reader<kd::msg::Command>("listener/command", kd::QosProfile::Command);
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(r.wait_for_data(50ms));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 45ms);
  std::mutex mu;
  std::vector<kd::msg::Command> got;
  std::atomic<int> calls{0};
  r.on_data([&] {
    ++calls;
    std::lock_guard<std::mutex> lock(mu);
    r.take(got);
  });
  auto w = pw->create_writer<kd::msg::Command>("listener/command", kd::QosProfile::Command);
  ASSERT_TRUE(w.wait_for_matched(1, 5s));
  ASSERT_TRUE(r.wait_for_matched(1, 5s));
  EXPECT_EQ(w.matched_count(), 1);
  EXPECT_EQ(r.matched_count(), 1);
  for (std::uint64_t i = 0; i < 20; ++i) {
    w.write(kd::pattern::make<kd::msg::Command>(i));
    std::this_thread::sleep_for(2ms);  // keep-last 1: give the listener time to take each
  }
  ASSERT_TRUE(kd::wait_until([&] {
    std::lock_guard<std::mutex> lock(mu);
    return !got.empty() && got.back().step == 19;
  }, 5s));
  EXPECT_GT(calls.load(), 0);
  r.on_data({});
  std::lock_guard<std::mutex> lock(mu);
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_LT(got[i - 1].step, got[i].step);
  for (auto& c : got) EXPECT_EQ(kd::pattern::mismatch(c), "");
}
