#include "proc.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#ifndef KAIROS_SOURCE_DIR
#define KAIROS_SOURCE_DIR "."
#endif

namespace kairos::bench {

Child::Child(const std::vector<std::string>& argv, const std::string& log, const std::vector<std::string>& env) {
  std::vector<char*> av;
  for (const auto& a : argv) av.push_back(const_cast<char*>(a.c_str()));
  av.push_back(nullptr);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    setpgid(0, 0);  // own process group: stop() reaches grandchildren too
    const int fd = open(log.empty() ? "/dev/null" : log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, 0);
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    execv(av[0], av.data());
    std::fprintf(stderr, "exec %s: %s\n", av[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid_, pid_);
}

Child::~Child() {
  if (pid_ > 0 && !reaped_) stop(std::chrono::milliseconds(1000));
}

Child::Child(Child&& o) noexcept : pid_(o.pid_), status_(o.status_), reaped_(o.reaped_) { o.pid_ = -1; }
Child& Child::operator=(Child&& o) noexcept {
  if (this != &o) {
    if (pid_ > 0 && !reaped_) stop(std::chrono::milliseconds(1000));
    pid_ = o.pid_;
    status_ = o.status_;
    reaped_ = o.reaped_;
    o.pid_ = -1;
  }
  return *this;
}

static int decode(int st) {
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  if (WIFSIGNALED(st)) return 128 + WTERMSIG(st);
  return -1;
}

bool Child::running() {
  if (pid_ <= 0 || reaped_) return false;
  int st = 0;
  const pid_t r = waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    reaped_ = true;
    status_ = decode(st);
    return false;
  }
  return true;
}

int Child::wait_for(std::chrono::milliseconds timeout) {
  if (pid_ <= 0) return -1;
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (!running()) return status_;
    if (std::chrono::steady_clock::now() >= end) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

int Child::stop(std::chrono::milliseconds grace) {
  if (pid_ <= 0) return -1;
  if (!running()) return status_;
  kill(-pid_, SIGTERM);
  kill(pid_, SIGTERM);
  if (wait_for(grace) >= 0) return status_;
  kill(-pid_, SIGKILL);
  kill(pid_, SIGKILL);
  int st = 0;
  waitpid(pid_, &st, 0);
  reaped_ = true;
  status_ = decode(st);
  return status_;
}

double mono_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

std::vector<pid_t> children_named(pid_t parent, const std::string& name) {
  std::vector<pid_t> out;
  DIR* d = opendir("/proc");
  if (!d) return out;
  while (dirent* e = readdir(d)) {
    char* end = nullptr;
    const long pid = std::strtol(e->d_name, &end, 10);
    if (*end != '\0' || pid <= 0) continue;
    std::ifstream f(std::string("/proc/") + e->d_name + "/stat");
    std::string line;
    if (!std::getline(f, line)) continue;
    // pid (comm) state ppid ...: comm may contain spaces, so split at the last ')'.
    const auto lp = line.find('('), rp = line.rfind(')');
    if (lp == std::string::npos || rp == std::string::npos) continue;
    const std::string comm = line.substr(lp + 1, rp - lp - 1);
    std::istringstream rest(line.substr(rp + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    // /proc comm is truncated to 15 characters.
    if (ppid == parent && comm == name.substr(0, 15)) out.push_back(static_cast<pid_t>(pid));
  }
  closedir(d);
  return out;
}

static long kb_line(const std::string& path, const std::string& key) {
  std::ifstream f(path);
  std::string line;
  const std::string k = key + ":";
  while (std::getline(f, line)) {
    if (line.rfind(k, 0) == 0) return std::strtol(line.c_str() + k.size(), nullptr, 10);
  }
  return -1;
}

long vm_rss_kb(pid_t pid) { return kb_line("/proc/" + std::to_string(pid) + "/status", "VmRSS"); }
long status_kb(pid_t pid, const std::string& key) { return kb_line("/proc/" + std::to_string(pid) + "/status", key); }
long pss_kb(pid_t pid) { return kb_line("/proc/" + std::to_string(pid) + "/smaps_rollup", "Pss"); }

ProcCounters proc_counters(pid_t pid) {
  ProcCounters c;
  const std::string dir = "/proc/" + std::to_string(pid);
  std::ifstream f(dir + "/stat");
  std::string line;
  if (!std::getline(f, line)) return c;
  const auto rp = line.rfind(')');
  if (rp == std::string::npos) return c;
  // After "pid (comm) ": state is field 3, utime 14, stime 15.
  std::istringstream rest(line.substr(rp + 2));
  std::string field;
  long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::strtol(field.c_str(), nullptr, 10);
    if (i == 15) stime = std::strtol(field.c_str(), nullptr, 10);
  }
  static const double tick_s = 1.0 / static_cast<double>(sysconf(_SC_CLK_TCK));
  c.cpu_s = static_cast<double>(utime + stime) * tick_s;
  // /proc/<pid>/status counts the main thread's switches only: sum the threads'.
  DIR* d = opendir((dir + "/task").c_str());
  if (!d) return c;
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] == '.') continue;
    const std::string st = dir + "/task/" + e->d_name + "/status";
    const long v = kb_line(st, "voluntary_ctxt_switches"), iv = kb_line(st, "nonvoluntary_ctxt_switches");
    if (v < 0 || iv < 0) continue;  // the thread just ended
    c.voluntary += v;
    c.involuntary += iv;
    c.ok = true;
  }
  closedir(d);
  return c;
}

NetCounters net_counters() {
  NetCounters n;
  {
    std::ifstream f("/proc/net/snmp");
    std::string head, vals;
    while (std::getline(f, head)) {
      if (head.rfind("Udp:", 0) != 0 || !std::getline(f, vals)) continue;
      std::istringstream hs(head), vs(vals);
      std::string h, v;
      while (hs >> h && vs >> v)
        if (h == "OutDatagrams") n.udp_out = std::strtol(v.c_str(), nullptr, 10);
      break;
    }
  }
  std::ifstream f("/proc/net/dev");
  std::string line;
  while (std::getline(f, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    name.erase(0, name.find_first_not_of(' '));
    if (name != "lo") continue;
    // rx: bytes packets errs drop fifo frame compressed multicast; tx: bytes packets ...
    std::istringstream vs(line.substr(colon + 1));
    long v[10] = {};
    for (long& x : v) vs >> x;
    n.lo_tx_bytes = v[8];
    n.lo_tx_packets = v[9];
  }
  return n;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

bool file_exists(const std::string& path) { return access(path.c_str(), F_OK) == 0; }
bool executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

std::string absolute(const std::string& p) {
  if (!p.empty() && p[0] == '/') return p;
  char cwd[4096];
  if (!getcwd(cwd, sizeof cwd)) return p;
  return std::string(cwd) + "/" + p;
}

std::string tail_of(const std::string& path, std::size_t lines) {
  std::ifstream f(path);
  std::vector<std::string> all;
  std::string l;
  while (std::getline(f, l)) all.push_back(l);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += "    " + all[i] + "\n";
  return out;
}

void plot(const std::string& kind, const std::string& dir) {
  std::string script = self_dir() + "/plot_bench.py";
  if (!file_exists(script)) script = std::string(KAIROS_SOURCE_DIR) + "/bench/plot_bench.py";
  const std::string py = file_exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  Child c({py, script, kind, dir}, dir + "/plot.log");
  const int rc = c.wait_for(std::chrono::seconds(120));
  if (rc != 0) std::fprintf(stderr, "kairos-bench: plotting failed (rc %d), see %s/plot.log\n", rc, dir.c_str());
}

}  // namespace kairos::bench
