#include "supervisor.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace kairos::launch {

Supervisor::~Supervisor() { stop_all(std::chrono::milliseconds(1000)); }

std::size_t Supervisor::spawn(const std::string& name, const std::vector<std::string>& argv,
                              const std::string& log_path, const std::vector<std::string>& env) {
  const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create " + log_path + ": " + std::strerror(errno));
  const pid_t parent = getpid();
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    close(fd);
    throw std::runtime_error("fork failed: " + std::string(std::strerror(errno)));
  }
  if (pid == 0) {
    // Child: die with the launcher, whatever kills it.
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the launcher died before prctl took effect
    setpgid(0, 0);  // own process group: a terminal's Ctrl-C reaches only the launcher, which stops us in order
    dup2(fd, 1);
    dup2(fd, 2);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    execv(args[0], args.data());
    const std::string msg = "kairos: cannot start " + argv[0] + ": " + std::strerror(errno) + "\n";
    (void)!write(2, msg.data(), msg.size());
    _exit(127);
  }
  close(fd);
  Child c;
  c.name = name;
  c.log_path = log_path;
  c.pid = pid;
  c.running = true;
  children_.push_back(c);
  return children_.size() - 1;
}

int Supervisor::poll() {
  int n = 0;
  for (Child& c : children_) {
    if (!c.running) continue;
    int status = 0;
    const pid_t r = waitpid(c.pid, &status, WNOHANG);
    if (r == c.pid) {
      c.running = false;
      c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      c.exited_at = std::chrono::steady_clock::now();
      ++n;
    }
  }
  return n;
}

bool Supervisor::wait(std::size_t i, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (children_[i].running) {
    poll();
    if (!children_[i].running) break;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

bool Supervisor::any_running() const {
  for (const Child& c : children_)
    if (c.running) return true;
  return false;
}

void Supervisor::stop_all(std::chrono::milliseconds grace) {
  poll();
  for (Child& c : children_)
    if (c.running) kill(c.pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (any_running() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    poll();
  }
  for (Child& c : children_) {
    if (!c.running) continue;
    kill(-c.pid, SIGKILL);  // its group too, should it have forked
    kill(c.pid, SIGKILL);
    int status = 0;
    waitpid(c.pid, &status, 0);
    c.running = false;
    c.exit_code = 128 + SIGKILL;
    c.exited_at = std::chrono::steady_clock::now();
  }
}

}  // namespace kairos::launch
