// Shared by the main() of kairos-sim, kairos-agent and kairos-planner:
// --dds/--domain flags, SIGINT/SIGTERM handling, exit codes, run directories.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

#include "kairos/dds/dds.hpp"
#include "kairos/node/exit_codes.hpp"

namespace kairos::node {

/// --dds and --domain, as every kairos executable spells them.
struct DdsFlags {
  std::string dds;  ///< empty: KAIROS_DDS, else cyclone
  int domain = 0;
  std::string secure;  ///< --secure DIR: DDS Security with this process's identity from DIR
  std::string transport;  ///< --transport udp|shm ("" = KAIROS_TRANSPORT, else udp); stored in KAIROS_TRANSPORT
};
/// The one --transport option (dds/transport.hpp): the nodes (add_dds_flags),
/// `kairos run` and kairos-bench. `default_text` says what "not given" means.
CLI::Option* add_transport_flag(CLI::App& app, std::string& value, const std::string& default_text);
void add_dds_flags(CLI::App& app, DdsFlags& f);
/// The DDS Security files of `identity` (sim, planner, agent-<i>) when --secure
/// is given, checked (security::check); disabled otherwise. Throws
/// security::ConfigError, one line naming the file and the fix (exit 3).
dds::Security security_for(const DdsFlags& f, const std::string& identity, std::size_t agents = 0);

/// Installs SIGINT/SIGTERM handlers that set the returned flag (and SIGPIPE ignore).
const std::atomic<bool>& install_stop_handlers();
/// The signal that set the stop flag (0 if none).
int stop_signal();

/// mkdir -p; false (errno set) on failure.
bool make_dirs(const std::string& path);

/// Directory of the running executable (/proc/self/exe), "." if unknown.
std::string self_dir();
/// kairos's data (plot_run.py, scenarios/), relative to the executable:
/// <prefix>/share/kairos when installed, build/share/kairos in the build tree.
std::string data_dir();

/// CLI11 check for a finite number > 0 (CLI::PositiveNumber lets nan and inf through).
CLI::Validator finite_positive();

/// Parses argv with CLI11; returns -1 to go on, else the exit code to return
/// (0 for --help, kExitUsage with a one-line message for a bad command line).
int parse_cli(CLI::App& app, int argc, char** argv);

/// Seconds since the process started (CLOCK_MONOTONIC relative to the first call in main).
double uptime_s();
void mark_process_start();


}  // namespace kairos::node
