#include "record_child.hpp"

#include <signal.h>
#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <thread>

#include "kairos/node/exit_codes.hpp"

namespace kairos::launch {

namespace {
std::string last_log_line(const std::string& path) {
  std::ifstream f(path);
  std::string line, last;
  while (std::getline(f, line))
    if (!line.empty()) last = line;
  return last;
}
}  // namespace

std::size_t start_recorder(Supervisor& sup, const RecordChild& r, const std::string& logs_dir) {
  const std::string ready = logs_dir + "/record.ready";
  ::unlink(ready.c_str());
  const std::string timeout = std::to_string(r.budget_s);
  std::vector<std::string> a{r.bin_dir + "/kairos-record", "--domain", std::to_string(r.domain),
                             "--out", r.out_dir + "/run.mcap", "--vehicles", std::to_string(r.vehicles),
                             "--ready-file", ready, "--start-timeout-s", timeout, "--idle-timeout-s", timeout};
  if (!r.dds.empty()) a.insert(a.end(), {"--dds", r.dds});
  const std::size_t i = sup.spawn("record", a, logs_dir + "/record.log", r.env);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (::access(ready.c_str(), F_OK) != 0) {
    sup.poll();
    const Child& c = sup.children()[i];
    if (!c.running)
      throw std::runtime_error("kairos-record failed (exit " + std::to_string(c.exit_code) + "): " + last_log_line(c.log_path));
    if (std::chrono::steady_clock::now() > deadline)
      throw std::runtime_error("kairos-record did not get ready within 20 s (log " + c.log_path + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return i;
}

std::string stop_recorder(Supervisor& sup, std::size_t child, std::chrono::milliseconds grace) {
  Child& c = sup.child(child);
  sup.poll();
  if (c.running) ::kill(c.pid, SIGTERM);
  if (!sup.wait(child, grace)) return "kairos-record did not finish run.mcap within " + std::to_string(grace.count()) + " ms";
  if (c.exit_code == node::kExitOk || c.exit_code == node::kExitInterrupted) return "";
  return "kairos-record failed (exit " + std::to_string(c.exit_code) + "): " + last_log_line(c.log_path);
}

}  // namespace kairos::launch
