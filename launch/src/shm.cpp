#include "shm.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <pwd.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include "kairos/node/exit_codes.hpp"

namespace kairos::launch::shm {
namespace {

using Clock = std::chrono::steady_clock;

std::string path(const char* name) { return std::string(kShmDir) + "/" + name; }

// RouDi's memory pools: chunks hold iceoryx's headers (~100 B) plus one sample
// (VehicleState 136 B, Command 64 B, SwarmState 3.6 kB); iceoryx's built-in
// configuration reserves 215 MB, which costs RouDi seconds to map at start.
constexpr const char* kRoudiConfig =
    "[general]\nversion = 1\n\n[[segment]]\n\n"
    "[[segment.mempool]]\nsize = 512\ncount = 8192\n\n"
    "[[segment.mempool]]\nsize = 8192\ncount = 1024\n\n"
    "[[segment.mempool]]\nsize = 131072\ncount = 32\n";

// Locks `file` with `op` (LOCK_SH / LOCK_EX), retrying until `timeout`.
int lock_file(const std::string& file, int op, std::chrono::milliseconds timeout) {
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) return -1;
  const auto end = Clock::now() + timeout;
  while (::flock(fd, op | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK || Clock::now() > end) {
      ::close(fd);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return fd;
}

struct StartLock {  // serializes starting, stopping and cleaning among kairos processes
  int fd;
  StartLock() : fd(lock_file(path("start"), LOCK_EX, std::chrono::seconds(30))) {}
  ~StartLock() {
    if (fd >= 0) ::close(fd);
  }
};

bool ensure_dir() {
  if (::mkdir(kShmDir, 01777) != 0 && errno != EEXIST) return false;
  ::chmod(kShmDir, 01777);  // shared by every user's runs, like /tmp
  return true;
}

bool alive(pid_t pid) { return pid > 0 && (::kill(pid, 0) == 0 || errno == EPERM); }

std::string comm_of(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/comm");
  std::string s;
  std::getline(f, s);
  return s;
}

// The RouDi kairos started (roudi.pid), if it still runs.
pid_t kairos_roudi() {
  std::ifstream f(path("roudi.pid"));
  pid_t pid = 0;
  if (!(f >> pid) || !alive(pid) || comm_of(pid) != "iox-roudi") return 0;
  return pid;
}

bool wait_gone(pid_t pid, std::chrono::milliseconds timeout) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    int st = 0;
    ::waitpid(pid, &st, WNOHANG);  // reaps it when it is our child
    if (!alive(pid) || comm_of(pid).empty()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

void stop_roudi(pid_t pid, std::vector<std::string>& removed) {
  ::kill(pid, SIGTERM);  // RouDi removes its segments and sockets on SIGTERM
  if (!wait_gone(pid, std::chrono::seconds(5))) {
    ::kill(pid, SIGKILL);
    wait_gone(pid, std::chrono::seconds(2));
  }
  removed.push_back("iox-roudi " + std::to_string(pid));
  ::unlink(path("roudi.pid").c_str());
}

void remove_if_present(const std::string& p, std::vector<std::string>& removed) {
  if (::unlink(p.c_str()) == 0) removed.push_back(p);
}

// What a killed RouDi and its killed clients leave: the segments, RouDi's
// socket and locks, and each client's socket /tmp/<runtime name> (Cyclone names
// its runtime iceoryx_rt_<pid>_<time>).
void remove_iceoryx_leftovers(std::vector<std::string>& removed) {
  remove_if_present("/dev/shm/iceoryx_mgmt", removed);
  if (const passwd* pw = ::getpwuid(::geteuid())) remove_if_present(std::string("/dev/shm/") + pw->pw_name, removed);
  remove_if_present("/tmp/roudi", removed);
  remove_if_present("/tmp/roudi.lock", removed);
  remove_if_present(dds::kRoudiLock, removed);
  if (DIR* d = ::opendir("/tmp")) {
    while (const dirent* e = ::readdir(d)) {
      const std::string n = e->d_name;
      if (n.rfind("iceoryx_rt_", 0) != 0) continue;
      const pid_t pid = static_cast<pid_t>(std::atol(n.c_str() + 11));
      if (!alive(pid)) remove_if_present("/tmp/" + n, removed);
    }
    ::closedir(d);
  }
}

std::vector<std::string> list_dev_shm(const char* prefix) {
  std::vector<std::string> out;
  if (DIR* d = ::opendir("/dev/shm")) {
    while (const dirent* e = ::readdir(d))
      if (std::strncmp(e->d_name, prefix, std::strlen(prefix)) == 0) out.push_back(std::string("/dev/shm/") + e->d_name);
    ::closedir(d);
  }
  return out;
}

// Fast DDS's own cleaner removes the segments and ports whose lock no live
// process holds.
// Every process's memory map that this user may read, concatenated.
std::string all_maps() {
  std::string out = " ";
  if (DIR* d = ::opendir("/proc")) {
    while (const dirent* e = ::readdir(d)) {
      if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
      std::ifstream f(std::string("/proc/") + e->d_name + "/maps");
      std::stringstream ss;
      ss << f.rdbuf();
      out += ss.str();
    }
    ::closedir(d);
  }
  return out;
}

std::vector<std::string> fastdds_files() {
  auto v = list_dev_shm("fastrtps_");
  for (std::string& p : list_dev_shm("sem.fastrtps_")) v.push_back(std::move(p));
  return v;
}

void clean_fastdds(std::vector<std::string>& removed) {
  const auto before = fastdds_files();
  if (before.empty()) return;
  const int rc = std::system("fastdds shm clean >/dev/null 2>&1");
  (void)rc;
  // It only looks at segments with their "_el" lock file. A process killed
  // while it set up a port leaves the port (and its semaphore) without one.
  std::string maps;
  for (const std::string& p : fastdds_files()) {
    if (p.size() > 3 && (p.compare(p.size() - 3, 3, "_el") == 0 || p.compare(p.size() - 3, 3, "_sl") == 0)) continue;
    if (p.rfind("/dev/shm/sem.", 0) == 0) continue;
    struct stat st {};
    if (::stat((p + "_el").c_str(), &st) == 0) continue;  // fastdds shm clean found it in use
    if (maps.empty()) maps = all_maps();
    const std::string name = p.substr(std::strlen("/dev/shm/"));
    if (maps.find(p) != std::string::npos) continue;  // mapped by a live process
    remove_if_present(p, removed);
    remove_if_present("/dev/shm/sem." + name + "_mutex", removed);
  }
  const auto after = fastdds_files();
  for (const std::string& p : before)
    if (std::find(after.begin(), after.end(), p) == after.end() &&
        std::find(removed.begin(), removed.end(), p) == removed.end())
      removed.push_back(p);
}

// Caller holds the start lock and no run holds the lease.
std::vector<std::string> clean_locked() {
  std::vector<std::string> removed;
  if (const pid_t pid = kairos_roudi()) stop_roudi(pid, removed);
  if (!dds::roudi_running()) remove_iceoryx_leftovers(removed);
  clean_fastdds(removed);
  return removed;
}

bool no_lease_holder() {
  const int fd = lock_file(path("lease"), LOCK_EX, std::chrono::milliseconds(0));
  if (fd < 0) return false;
  ::close(fd);
  return true;
}

pid_t spawn_roudi(std::string& error) {
  {
    std::ofstream c(path("roudi.toml"));
    c << kRoudiConfig;
  }
  const std::string log = path("roudi.log");
  const std::string cfg = path("roudi.toml");
  const pid_t pid = ::fork();
  if (pid < 0) {
    error = std::string("fork: ") + std::strerror(errno);
    return 0;
  }
  if (pid == 0) {
    ::setsid();  // outlives this run while another run holds the lease
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::chdir("/");
    // Monitoring off: on a loaded host a client that misses its keep-alives
    // would be declared dead and its ports removed mid-run (seen at load 150);
    // the resources of a killed client go with RouDi, stopped by the last run.
    ::execlp("iox-roudi", "iox-roudi", "-c", cfg.c_str(), "-l", "warning", "-m", "off", static_cast<char*>(nullptr));
    std::fprintf(stderr, "exec iox-roudi: %s\n", std::strerror(errno));
    ::_exit(127);
  }
  {
    std::ofstream p(path("roudi.pid"));
    p << pid << '\n';
  }
  // Ready once it holds its lock and has created its socket.
  const auto end = Clock::now() + std::chrono::seconds(10);
  while (Clock::now() < end) {
    int st = 0;
    if (::waitpid(pid, &st, WNOHANG) == pid) {
      std::ifstream l(log);
      std::string line, last;
      while (std::getline(l, line))
        if (!line.empty()) last = line;
      error = "iox-roudi exited at start" + (last.empty() ? std::string() : ": " + last) +
              " (is the package iceoryx installed? scripts/setup-deps.sh)";
      ::unlink(path("roudi.pid").c_str());
      return 0;
    }
    struct stat s {};
    if (dds::roudi_running() && ::stat("/tmp/roudi", &s) == 0) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  error = "iox-roudi did not become ready within 10 s (log " + log + ")";
  std::vector<std::string> ignored;
  stop_roudi(pid, ignored);
  return 0;
}

}  // namespace

std::unique_ptr<Lease> Lease::acquire(const std::vector<dds::Vendor>& vendors, std::string& error) {
  if (!ensure_dir()) {
    error = std::string("cannot create ") + kShmDir + ": " + std::strerror(errno);
    return nullptr;
  }
  StartLock start;
  if (start.fd < 0) {
    error = std::string("cannot lock ") + path("start");
    return nullptr;
  }
  if (no_lease_holder()) clean_locked();  // what killed runs left
  std::unique_ptr<Lease> l(new Lease);
  l->lease_fd_ = lock_file(path("lease"), LOCK_SH, std::chrono::seconds(5));
  if (l->lease_fd_ < 0) {
    error = std::string("cannot lock ") + path("lease");
    return nullptr;
  }
  const bool cyclone = std::find(vendors.begin(), vendors.end(), dds::Vendor::Cyclone) != vendors.end();
  if (cyclone && !dds::roudi_running()) {
    if (spawn_roudi(error) == 0) return nullptr;  // ~Lease releases the lease
  }
  return l;
}

Lease::~Lease() {
  if (lease_fd_ < 0) return;
  StartLock start;
  // Last holder: converting to exclusive succeeds only when no other run holds it.
  const bool last = ::flock(lease_fd_, LOCK_EX | LOCK_NB) == 0;
  ::close(lease_fd_);
  if (last && start.fd >= 0) clean_locked();
}

std::vector<std::string> clean_stale() {
  if (!ensure_dir()) return {};
  StartLock start;
  if (start.fd < 0 || !no_lease_holder()) return {};
  return clean_locked();
}

RunTransport run_transport(const std::string& asked, dds::Transport default_transport,
                           const std::vector<dds::Vendor>& vendors) {
  RunTransport r;
  const dds::Transport want = asked.empty() ? default_transport : *dds::parse_transport(asked);
  if (want == dds::Transport::Udp) return r;
  std::string why;
  r.lease = Lease::acquire(vendors, why);
  if (r.lease) {
    r.transport = dds::Transport::Shm;
  } else if (asked.empty()) {
    std::fprintf(stderr, "kairos: shared memory not available (%s); using --transport udp\n", why.c_str());
  } else {
    r.error = "--transport shm: " + why + " (or use --transport udp)";
  }
  return r;
}

int shm_main(int argc, char** argv) {
  const std::string cmd = argc >= 2 ? argv[1] : "";
  if (cmd == "clean") {
    ensure_dir();
    if (!no_lease_holder()) {
      std::printf("kairos shm: a run holds the shared memory (%s/lease); nothing removed\n", kShmDir);
      return node::kExitOk;
    }
    const auto removed = clean_stale();
    for (const std::string& r : removed) std::printf("removed %s\n", r.c_str());
    std::printf("kairos shm: %zu left-over(s) removed\n", removed.size());
    return node::kExitOk;
  }
  if (cmd == "status") {
    ensure_dir();
    std::printf("RouDi: %s%s\n", dds::roudi_running() ? "running" : "not running",
                kairos_roudi() ? " (started by kairos)" : "");
    std::printf("runs holding the lease: %s\n", no_lease_holder() ? "none" : "some");
    for (const char* pre : {"iceoryx", "fastrtps_", "sem.fastrtps_"})
      for (const std::string& p : list_dev_shm(pre)) std::printf("%s\n", p.c_str());
    return node::kExitOk;
  }
  std::fprintf(stderr,
               "usage: kairos shm clean   (remove what killed --transport shm runs left in /dev/shm and /tmp)\n"
               "       kairos shm status\n");
  return cmd.empty() || cmd == "--help" || cmd == "-h" ? (cmd.empty() ? node::kExitUsage : node::kExitOk)
                                                        : node::kExitUsage;
}

}  // namespace kairos::launch::shm
