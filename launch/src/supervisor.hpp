// Child-process supervision for `kairos run`: spawn, watch, stop. No child
// ever outlives the launcher: each child asks the kernel for SIGKILL when the
// launcher dies (PR_SET_PDEATHSIG), and every stop path ends in SIGKILL.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <string>
#include <vector>

namespace kairos::launch {

struct Child {
  std::string name;      ///< "sim", "planner", "agent-3"
  std::string log_path;  ///< stdout + stderr of the child
  pid_t pid = -1;
  bool running = false;
  int exit_code = -1;    ///< exit status, or 128 + signal number
  std::chrono::steady_clock::time_point exited_at;
};

class Supervisor {
 public:
  ~Supervisor();  ///< stops every child still running (SIGTERM, then SIGKILL)

  /// Starts argv (argv[0] an absolute path) with extra environment entries;
  /// returns the index of the child. Throws std::runtime_error on failure.
  std::size_t spawn(const std::string& name, const std::vector<std::string>& argv, const std::string& log_path,
                    const std::vector<std::string>& env = {});

  /// Reaps exited children (non-blocking). Returns how many exited now.
  int poll();
  /// Waits until child i exits or the timeout passes; true if it exited.
  bool wait(std::size_t i, std::chrono::milliseconds timeout);
  /// SIGTERM to every running child, then SIGKILL to those still running
  /// after `grace`; waits for all of them.
  void stop_all(std::chrono::milliseconds grace);

  const std::vector<Child>& children() const { return children_; }
  Child& child(std::size_t i) { return children_[i]; }
  bool any_running() const;

 private:
  std::vector<Child> children_;
};

}  // namespace kairos::launch
