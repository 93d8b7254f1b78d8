#include "kairos/node/common.hpp"

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>

#include "kairos/dds/transport.hpp"
#include "kairos/security/security.hpp"

namespace kairos::node {

namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
extern "C" void on_stop_signal(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
}
std::chrono::steady_clock::time_point g_start = std::chrono::steady_clock::now();
}  // namespace

void add_dds_flags(CLI::App& app, DdsFlags& f) {
  app.add_option("--dds", f.dds, "DDS vendor: cyclone|fastdds (default: env KAIROS_DDS, else cyclone)");
  app.add_option("--domain", f.domain, "DDS domain id 0..232 (default 0)")->check(CLI::Range(0, 232));
  add_transport_flag(app, f.transport, "env KAIROS_TRANSPORT, else udp")->each([](const std::string& v) {
    if (auto t = dds::parse_transport(v)) dds::set_transport(*t);  // read by the vendor plugins
  });
  app.add_option("--secure", f.secure, "DDS Security: directory made by `kairos security init` (default: off)");
}

CLI::Option* add_transport_flag(CLI::App& app, std::string& value, const std::string& default_text) {
  return app
      .add_option("--transport", value,
                  "same-host data path: udp, or shm (shared memory: Cyclone over iceoryx's RouDi, Fast DDS's SHM "
                  "transport; docs/shm.md) (default: " + default_text + ")")
      ->check(CLI::IsMember({"udp", "shm"}));
}

dds::Security security_for(const DdsFlags& f, const std::string& identity, std::size_t agents) {
  if (f.secure.empty()) return {};
  if (f.domain > security::kMaxSecureDomainId)
    throw security::ConfigError("--secure: domain " + std::to_string(f.domain) + " is above " +
                                std::to_string(security::kMaxSecureDomainId) +
                                ", the highest DDS Security allows on Cyclone (use --domain 1-" +
                                std::to_string(security::kMaxSecureDomainId) + ")");
  return security::check(f.secure, identity, agents);
}

const std::atomic<bool>& install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
  return g_stop;
}

int stop_signal() { return g_signal.load(); }

bool make_dirs(const std::string& path) {
  std::string cur;
  for (std::size_t i = 0; i <= path.size(); ++i) {
    if (i == path.size() || path[i] == '/') {
      if (!cur.empty() && mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST) return false;
    }
    if (i < path.size()) cur += path[i];
  }
  return true;
}

std::string self_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  std::string p(buf);
  return p.substr(0, p.find_last_of('/'));
}

#ifndef KAIROS_DATA_RELDIR
#define KAIROS_DATA_RELDIR "../share/kairos"
#endif

std::string data_dir() { return self_dir() + "/" KAIROS_DATA_RELDIR; }

CLI::Validator finite_positive() {
  return CLI::Validator(
      [](std::string& text) {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v)) return "Failed parsing number: " + text;
        if (!(std::isfinite(v) && v > 0.0)) return "Number not finite and > 0: (" + text + ")";
        return std::string();
      },
      "POSITIVE");
}

int parse_cli(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s (see --help)\n", app.get_name().c_str(), e.what());
    return kExitUsage;
  }
  return -1;
}

void mark_process_start() { g_start = std::chrono::steady_clock::now(); }
double uptime_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - g_start).count(); }


}  // namespace kairos::node
