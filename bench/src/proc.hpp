// Bounded child processes for the benchmark driver: spawn with stdout/stderr
// to a file, wait with a deadline, SIGTERM then SIGKILL the process group on
// timeout or destruction (no orphans).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

#include "kairos/node/common.hpp"

namespace kairos::bench {

class Child {
 public:
  Child() = default;
  // argv[0] is the executable path. `log` receives stdout and stderr ("" = /dev/null).
  Child(const std::vector<std::string>& argv, const std::string& log, const std::vector<std::string>& env = {});
  ~Child();
  Child(Child&& o) noexcept;
  Child& operator=(Child&& o) noexcept;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  // Exit code (128+signal when killed by a signal), or -1 on timeout (still running).
  int wait_for(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL after `grace`; returns the exit code.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  bool reaped_ = false;
};

// Directory of the running executable, and mkdir -p: the processes' own helpers.
using node::self_dir;
using node::make_dirs;
// CLOCK_MONOTONIC [s].
double mono_s();
// Child pids (direct) of `parent` whose /proc/<pid>/comm equals `name`.
std::vector<pid_t> children_named(pid_t parent, const std::string& name);
// VmRSS of a process [kB], -1 when gone.
long vm_rss_kb(pid_t pid);
// A "Key:" line of /proc/<pid>/status (e.g. "RssAnon") [kB], -1 when gone.
long status_kb(pid_t pid, const std::string& key);
// Pss of /proc/<pid>/smaps_rollup [kB] (shared pages divided among their users), -1 when gone.
long pss_kb(pid_t pid);
// What the kernel has counted for one process so far: CPU time (user +
// system) and context switches (voluntary: a thread blocked, i.e. one per
// wake-up; involuntary: preempted), both summed over its threads. ok = false when it is gone.
struct ProcCounters {
  bool ok = false;
  double cpu_s = 0;
  long voluntary = 0;
  long involuntary = 0;
};
ProcCounters proc_counters(pid_t pid);
// This network namespace's UDP datagrams sent (/proc/net/snmp OutDatagrams)
// and bytes / packets sent on lo (/proc/net/dev): per run only when the run
// has the namespace to itself (unshare -rn). -1 when unreadable.
struct NetCounters {
  long udp_out = -1;
  long lo_tx_bytes = -1;
  long lo_tx_packets = -1;
};
NetCounters net_counters();
// Whole file as a string ("" when missing).
std::string slurp(const std::string& path);
bool file_exists(const std::string& path);
bool executable(const std::string& path);
// `p` made absolute against the current directory.
std::string absolute(const std::string& p);
// The last `lines` lines of a file, indented (for error messages).
std::string tail_of(const std::string& path, std::size_t lines = 6);
// Runs /usr/bin/python3 plot_bench.py KIND DIR (Debian's interpreter sees
// matplotlib); a failure is reported on stderr, never fatal.
void plot(const std::string& kind, const std::string& dir);

}  // namespace kairos::bench
