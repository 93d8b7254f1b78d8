// Test support: run a real executable with a hard timeout (no test can hang),
// capture its exit status and output, and read JSON files it wrote.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace kairos::test {

/// The factor every process timeout is stretched by: KAIROS_TEST_TIMEOUT_SCALE
/// (set for the sanitizer builds by tests/sanitizers/sanitizers.cmake), else 1.
inline double timeout_scale() {
  const char* v = std::getenv("KAIROS_TEST_TIMEOUT_SCALE");
  const double s = v ? std::atof(v) : 1.0;
  return s >= 1.0 ? s : 1.0;
}

struct ProcessResult {
  int exit_code = -1;     ///< exit status, or 128 + signal
  bool timed_out = false;
  std::string output;     ///< stdout + stderr
};

/// Runs argv (argv[0] an absolute path) with environment additions, killing
/// its whole process group after `timeout` (times timeout_scale()).
inline ProcessResult run_process(const std::vector<std::string>& argv, std::chrono::seconds timeout,
                                 const std::vector<std::string>& env = {}) {
  const std::string log = "/tmp/kairos-test-" + std::to_string(getpid()) + "-" +
                          std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()) + ".log";
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    for (const auto& e : env) putenv(const_cast<char*>(e.c_str()));
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  ProcessResult r;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(timeout * timeout_scale());
  int status = 0;
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    if (std::chrono::steady_clock::now() > deadline) {
      r.timed_out = true;
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  r.output = ss.str();
  unlink(log.c_str());
  return r;
}

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) return nlohmann::json();
  return nlohmann::json::parse(f, nullptr, false);
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// A fresh, empty directory under the test temp dir.
inline std::string fresh_dir(const std::string& name) {
  const std::string d = "/tmp/kairos-tests/" + name + "-" + std::to_string(getpid());
  const std::string cmd = "rm -rf '" + d + "' && mkdir -p '" + d + "'";
  if (std::system(cmd.c_str()) != 0) return "";
  return d;
}

}  // namespace kairos::test
