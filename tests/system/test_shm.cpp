// --transport shm through `kairos run`: Cyclone DDS over iceoryx (a RouDi the
// run starts and stops) and Fast DDS over its shared-memory transport.
//  - Each vendor's lockstep catch equals the in-process run byte for byte, and
//    its hot path does not go through UDP: the run has a network namespace of
//    its own, whose UDP counters (/proc/net/snmp) see only this run. Over UDP
//    every state and every command is at least one datagram (2 N steps); with
//    shared memory only discovery, the plan, the status and their
//    acknowledgements are left.
//  - After a kill -9 of every process of a shm run (launcher, sim, planner,
//    agents, RouDi), `kairos shm clean` — what the next `kairos run --transport
//    shm` does first — leaves nothing of kairos or iceoryx in /dev/shm or
//    running.
// The tests share the host's one RouDi (iceoryx 2.0) and the kill test stops
// it: ctest runs them one at a time (RESOURCE_LOCK iceoryx).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <dirent.h>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "kairos_run.hpp"

using namespace kairos::test;

namespace {
// "Udp: InDatagrams NoPorts ..." -> InDatagrams: the datagrams some socket of
// the namespace received (NoPorts, Fast DDS's announcements to the unused
// ports of its peer range, are not counted).
long udp_in_datagrams(const std::string& snmp) {
  std::istringstream in(snmp);
  std::string names, values, line;
  while (std::getline(in, line)) {
    if (line.rfind("Udp: ", 0) != 0) continue;
    if (names.empty()) {
      names = line;
    } else {
      values = line;
      break;
    }
  }
  std::istringstream n(names), v(values);
  std::string name, value;
  while (n >> name && v >> value)
    if (name == "InDatagrams") return std::stol(value);
  return -1;
}

struct NetnsRun {
  ProcessResult proc;
  int kairos_exit = -1;
  long udp_in = -1;
  nlohmann::json metrics;
  std::string dir;
};

// `kairos run ... --transport shm` inside a new network namespace (lo only).
NetnsRun run_in_netns(const std::string& name, const std::vector<std::string>& extra) {
  NetnsRun r;
  r.dir = fresh_dir(name);
  std::string cmd = "ip link set lo up && '" + kBin + "' run '" + kCatch + "' --no-plot --out '" + r.dir + "'";
  for (const std::string& a : extra) cmd += " '" + a + "'";
  cmd += "; echo $? > '" + r.dir + "/rc'; cat /proc/net/snmp > '" + r.dir + "/snmp'";
  r.proc = run_process({"/usr/bin/unshare", "--net", "/bin/sh", "-c", cmd}, std::chrono::seconds(300));
  const std::string rc = read_file(r.dir + "/rc");
  if (!rc.empty()) r.kairos_exit = std::stoi(rc);
  r.udp_in = udp_in_datagrams(read_file(r.dir + "/snmp"));
  r.metrics = read_json(r.dir + "/metrics.json");
  return r;
}

void shm_lockstep_equals_inprocess(const std::string& vendor, int domain) {
  const NetnsRun r = run_in_netns("shm-" + vendor, {"--dds", vendor, "--transport", "shm", "--domain", std::to_string(domain)});
  ASSERT_EQ(r.kairos_exit, 0) << r.proc.output << read_file(r.dir + "/logs/sim.log");
  ASSERT_TRUE(r.metrics.is_object());
  const std::string csv = read_file(r.dir + "/trajectory.csv");
  ASSERT_GT(csv.size(), 1000000u);
  EXPECT_TRUE(csv == inprocess_catch_csv()) << "shm lockstep trajectory differs from the in-process run";
  const long steps = std::lround(r.metrics["sim_s"].get<double>() / 0.001);
  const long agents = static_cast<long>(r.metrics["vehicles"].size());
  const long hot_path = 2 * agents * steps;  // states + commands, each >= 1 datagram over UDP
  ASSERT_GT(r.udp_in, 0) << "no UDP counters read (discovery is on UDP)";
  // Measured: Cyclone 359, Fast DDS 1500 for 48 000 (over udp: 49 679 and 50 225).
  EXPECT_LT(r.udp_in, hot_path / 10) << r.udp_in << " UDP datagrams received for " << hot_path
                                     << " hot-path samples: the states and commands went over UDP";
  std::printf("%s --transport shm: %ld UDP datagrams received for %ld hot-path samples\n", vendor.c_str(), r.udp_in,
              hot_path);
}

std::vector<pid_t> pids_matching(const std::string& needle) {
  std::vector<pid_t> out;
  DIR* d = opendir("/proc");
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    if (!std::isdigit(static_cast<unsigned char>(e->d_name[0]))) continue;
    std::string cmd = read_file(std::string("/proc/") + e->d_name + "/cmdline");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    if (cmd.find(needle) != std::string::npos) out.push_back(static_cast<pid_t>(std::atoi(e->d_name)));
  }
  closedir(d);
  return out;
}

std::set<std::string> shm_entries() {
  std::set<std::string> names;
  for (const char* dir : {"/dev/shm", "/tmp"})
    if (DIR* d = opendir(dir)) {
      while (dirent* e = readdir(d)) {
        const std::string n = e->d_name;
        if (n.rfind("iceoryx", 0) == 0 || n.rfind("fastrtps_", 0) == 0 || n.rfind("sem.fastrtps_", 0) == 0 || n == "roudi" || n == "root" ||
            n == "iox-unique-roudi.lock" || n == "roudi.lock")
          names.insert(std::string(dir) + "/" + n);
      }
      closedir(d);
    }
  return names;
}
}  // namespace

TEST(ShmTransport, CycloneOverIceoryxEqualsTheInProcessRunAndKeepsStatesAndCommandsOffUdp) {
  shm_lockstep_equals_inprocess("cyclone", kDomainBase + 0);
}

TEST(ShmTransport, FastDdsOverSharedMemoryEqualsTheInProcessRunAndKeepsStatesAndCommandsOffUdp) {
  shm_lockstep_equals_inprocess("fastdds", kDomainBase + 1);
}

TEST(ShmTransport, AfterKill9OfEveryProcessNothingOfKairosOrIceoryxIsLeft) {
  // Before: nothing of a previous run (the cleanup path is idempotent).
  run_process({kBin, "shm", "clean"}, std::chrono::seconds(30));
  const std::set<std::string> before = shm_entries();  // of live processes outside this test, if any
  for (const std::string& e : before) ASSERT_EQ(e.find("iceoryx"), std::string::npos) << "a RouDi runs: " << e;
  const int domain = kDomainBase + 2;
  const std::string dir = fresh_dir("shm-kill");
  const std::string dom = "--domain " + std::to_string(domain) + " ";
  // Sim and planner on Fast DDS (its segments), agents on Cyclone (RouDi's).
  const pid_t launcher = fork();
  if (launcher == 0) {
    setpgid(0, 0);
    const int fd = ::open((dir + "/kairos.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execl(kBin.c_str(), kBin.c_str(), "run", kCatch.c_str(), "--no-plot", "--out", dir.c_str(), "--transport", "shm",
          "--dds-sim", "fastdds", "--dds-planner", "fastdds", "--dds-agents", "cyclone", "--domain",
          std::to_string(domain).c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Running: both agents attached to iceoryx's segment, the sim's Fast DDS segments made.
  bool up = false;
  for (int i = 0; i < 600 && !up; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const auto agents = pids_matching("kairos-agent");
    int attached = 0;
    for (pid_t p : agents) {
      const std::string cmd = read_file("/proc/" + std::to_string(p) + "/cmdline");
      if (cmd.find(std::to_string(domain)) == std::string::npos) continue;
      if (read_file("/proc/" + std::to_string(p) + "/maps").find("/dev/shm/iceoryx_mgmt") != std::string::npos) ++attached;
    }
    bool fast = false;
    for (const std::string& e : shm_entries()) fast |= e.rfind("/dev/shm/fastrtps_", 0) == 0;
    up = attached == 2 && fast;
  }
  ASSERT_TRUE(up) << read_file(dir + "/kairos.log");
  const std::string roudi_pid = read_file("/tmp/kairos-shm/roudi.pid");
  ASSERT_FALSE(roudi_pid.empty());
  // kill -9 of everything: the launcher first (it could clean up otherwise), its children, RouDi.
  kill(launcher, SIGKILL);
  waitpid(launcher, nullptr, 0);
  for (pid_t p : pids_matching(dom)) kill(p, SIGKILL);
  kill(std::stoi(roudi_pid), SIGKILL);
  for (int i = 0; i < 100 && (!pids_matching(dom).empty() || kill(std::stoi(roudi_pid), 0) == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(pids_matching(dom).empty());
  EXPECT_FALSE(shm_entries().empty()) << "a kill -9 leaves segments behind (else this test shows nothing)";

  const auto clean = run_process({kBin, "shm", "clean"}, std::chrono::seconds(30));
  EXPECT_EQ(clean.exit_code, 0) << clean.output;
  std::set<std::string> left;
  for (const std::string& e : shm_entries())
    if (!before.count(e)) left.insert(e);
  std::string names;
  for (const std::string& e : left) names += " " + e;
  EXPECT_TRUE(left.empty()) << "left after kill -9 and kairos shm clean:" << names << "\n" << clean.output;
  EXPECT_TRUE(pids_matching(dom).empty());
  EXPECT_TRUE(pids_matching("iox-roudi").empty()) << "a RouDi still runs";
}
