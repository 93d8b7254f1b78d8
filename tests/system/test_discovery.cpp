// Static discovery (kairos run --discovery peers; kairos/dds/discovery.hpp):
//  - two probes with fixed participant indices, each naming the other as its
//    peer, match and deliver, while a multicast participant on the same domain
//    never sees them (nothing of theirs is multicast): the mode is real;
//  - a lockstep catch over peers discovery, per vendor and mixed, writes the
//    in-process run's trajectory.csv byte for byte;
//  - bad settings are one line and exit 3; a fixed index whose port another
//    process holds is one line and exit 2 on each vendor; a run whose peers
//    never answer ends with exit 2 within its --timeout-s.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>
#include <thread>
#include <vector>

#include "kairos_run.hpp"

using namespace kairos::test;

namespace {
std::string domain(int offset) { return std::to_string(kDomainBase + offset); }

int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

// Writer (index 3) and reader (index 4) over peers, and a Cyclone multicast
// reader on the same domain that must time out (exit 4) without a match.
void probe_pair(const std::string& vendor, const std::string& dom) {
  ProcessResult writer, reader, outsider;
  std::thread t_out([&] {
    outsider = run_process({kProbe, "--dds", "cyclone", "--domain", dom, "--role", "reader", "--type", "plan", "--count", "5",
                            "--timeout-ms", "6000"},
                           std::chrono::seconds(30));
  });
  std::thread t_r([&] {
    reader = run_process({kProbe, "--dds", vendor, "--domain", dom, "--role", "reader", "--type", "plan", "--count", "5",
                          "--timeout-ms", "20000"},
                         std::chrono::seconds(40), {"KAIROS_DISCOVERY_INDEX=4", "KAIROS_DISCOVERY_PEERS=3@127.0.0.1"});
  });
  std::thread t_w([&] {
    writer = run_process({kProbe, "--dds", vendor, "--domain", dom, "--role", "writer", "--type", "plan", "--count", "5",
                          "--wait-matched", "1", "--linger-ms", "6000", "--timeout-ms", "20000"},
                         std::chrono::seconds(40), {"KAIROS_DISCOVERY_INDEX=3", "KAIROS_DISCOVERY_PEERS=4@127.0.0.1"});
  });
  t_w.join();
  t_r.join();
  t_out.join();
  EXPECT_EQ(writer.exit_code, 0) << writer.output;
  EXPECT_EQ(reader.exit_code, 0) << reader.output;
  // Exit 4: no match within --timeout-ms (the plan is transient-local: a
  // matched reader would have got every sample, even a late one).
  EXPECT_EQ(outsider.exit_code, 4) << "a multicast participant saw the peers-mode writer:\n" << outsider.output;
}

void lockstep_identical(const std::string& name, std::vector<std::string> dds_args, const std::string& dom) {
  const std::string dir = fresh_dir("disc-" + name);
  std::vector<std::string> argv{kBin, "run", kCatch, "--discovery", "peers", "--domain", dom, "--no-plot", "--out", dir};
  argv.insert(argv.end(), dds_args.begin(), dds_args.end());
  const ProcessResult p = run_process(argv, std::chrono::seconds(240));
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_NE(p.output.find("peers discovery (--discovery peers)"), std::string::npos) << p.output;
  const auto m = read_json(dir + "/metrics.json");
  ASSERT_TRUE(m.is_object()) << p.output;
  EXPECT_EQ(m["success"], true) << m.dump(2);
  const std::string csv = read_file(dir + "/trajectory.csv");
  ASSERT_FALSE(inprocess_catch_csv().empty());
  ASSERT_GT(csv.size(), 1000000u);
  EXPECT_TRUE(csv == inprocess_catch_csv()) << "trajectory.csv over peers discovery differs from the in-process run's";
}

}  // namespace

TEST(Discovery, PeersProbesMatchAndAMulticastParticipantDoesNotSeeThem) {
  int k = 0;
  for (const std::string& v : vendors()) {
    SCOPED_TRACE(v);
    probe_pair(v, domain(k++));
  }
}

TEST(Discovery, CycloneLockstepOverPeersEqualsInProcess) {
#ifndef KAIROS_TEST_CYCLONE
  GTEST_SKIP() << "Cyclone DDS not built";
#endif
  lockstep_identical("cyclone", {"--dds", "cyclone"}, domain(2));
}

TEST(Discovery, FastDdsLockstepOverPeersEqualsInProcess) {
#ifndef KAIROS_TEST_FASTDDS
  GTEST_SKIP() << "Fast DDS not built";
#endif
  lockstep_identical("fastdds", {"--dds", "fastdds"}, domain(3));
}

TEST(Discovery, MixedVendorsLockstepOverPeersEqualsInProcess) {
#if !defined(KAIROS_TEST_FASTDDS) || !defined(KAIROS_TEST_CYCLONE)
  GTEST_SKIP() << "needs both vendors";
#endif
  lockstep_identical("mixed", {"--dds-sim", "fastdds", "--dds-planner", "cyclone", "--dds-agents", "fastdds"}, domain(4));
}

// Each bad setting: exit 3 and one line naming the problem, before any process starts.
TEST(Discovery, BadSettingsAreOneLineAndExit3) {
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> env;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"--discovery", "gossip"}, {}, "--discovery 'gossip' is not auto, multicast or peers"},
      {{"--discovery", "peers", "--peers", "10.0.0.300"}, {}, "--peers: '10.0.0.300' is not an IPv4 address"},
      {{"--discovery", "multicast", "--peers", "127.0.0.1"}, {}, "--peers lists hosts for --discovery peers"},
      {{"--discovery", "peers", "--agents", "200"}, {}, "203 participants need indices up to 202"},
      {{"--discovery", "peers"}, {"CYCLONEDDS_URI=<CycloneDDS/>"}, "CYCLONEDDS_URI is set"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv{kBin, "run", kCatch, "--domain", domain(5), "--no-plot", "--out", fresh_dir("disc-bad")};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto t0 = std::chrono::steady_clock::now();
    const ProcessResult p = run_process(argv, std::chrono::seconds(30), c.env);
    EXPECT_EQ(p.exit_code, 3) << p.output;
    EXPECT_NE(p.output.find(c.says), std::string::npos) << p.output;
    EXPECT_EQ(count_lines(p.output), 1) << p.output;
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10)) << p.output;
  }
}

// Agents whose peers never answer (no sim or planner on the domain): the run
// ends at its --timeout-s with exit 2 and says so, and no child outlives it.
TEST(Discovery, UnansweredPeersEndTheRunWithExit2WithinItsBudget) {
  const std::string dir = fresh_dir("disc-alone");
  const auto t0 = std::chrono::steady_clock::now();
  const ProcessResult p = run_process({kBin, "run", kCatch, "--only", "agents=0-1", "--domain", domain(6), "--discovery",
                                       "peers", "--timeout-s", "8", "--no-plot", "--out", dir},
                                      std::chrono::seconds(60));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(p.timed_out) << p.output;
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_NE(p.output.find("run exceeded its 8 s budget"), std::string::npos) << p.output;
  EXPECT_LT(wall, 8.0 + 10.0) << "the launcher's 8 s budget, plus its stop grace";
}

// Another process holds participant index 3's SPDP port: a peers-mode
// participant with that index says so in one line and the probe exits 2.
TEST(Discovery, ATakenIndexIsOneLineAndExit2) {
  const int dom = kDomainBase + 1;
  const int port = 7400 + 250 * dom + 10 + 2 * 3;
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0) << "port " << port << " busy before the test";
  for (const std::string& v : vendors()) {
    SCOPED_TRACE(v);
    const ProcessResult p = run_process({kProbe, "--dds", v, "--domain", std::to_string(dom), "--role", "reader", "--type",
                                         "plan", "--count", "1", "--timeout-ms", "3000"},
                                        std::chrono::seconds(30), {"KAIROS_DISCOVERY_INDEX=3", "KAIROS_DISCOVERY_PEERS=4@127.0.0.1"});
    EXPECT_EQ(p.exit_code, 2) << p.output;
    EXPECT_NE(p.output.find("participant index 3 (UDP port " + std::to_string(port) + ") on domain " + std::to_string(dom) +
                            " is taken by another DDS participant"),
              std::string::npos)
        << p.output;
    EXPECT_EQ(count_lines(p.output), 1) << p.output;
  }
  ::close(fd);
}
