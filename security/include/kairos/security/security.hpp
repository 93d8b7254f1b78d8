// DDS Security (OMG DDS-Security 1.1) for kairos: the PKI directory that
// `kairos security init` writes, the least-privilege policy of each process,
// and the checks a process runs on its files before it creates a participant.
//
// A directory DIR holds
//   identity_ca.pem, permissions_ca.pem, governance.p7s        (shared)
//   <identity>/cert.pem, key.pem (0600), permissions.p7s       (one per process)
//   ca/identity_ca.key, ca/permissions_ca.key (0600, dir 0700) (only where DIR was made)
// with identities sim, planner, agent-0 .. agent-<N-1> and monitor.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "kairos/dds/dds.hpp"

namespace kairos::security {

/// A problem with the security files: one line naming the file and the fix.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The highest domain id a secure run can use: Cyclone 0.10's access-control
/// parser refuses domain ids above 230 in governance and permissions.
constexpr int kMaxSecureDomainId = 230;

std::string sim_identity();                  // "sim"
std::string planner_identity();              // "planner"
std::string agent_identity(std::size_t id);  // "agent-<id>"
std::string monitor_identity();              // "monitor": reads every topic, writes none

/// What one identity may publish and subscribe (topic names or fnmatch
/// patterns). The one definition of least privilege: init writes it into the
/// permissions, check() verifies the permissions allow it.
struct Grant {
  std::string identity;
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};
/// The grant of `identity` in a swarm of `agents` vehicles; throws ConfigError
/// for an unknown identity.
Grant grant_for(const std::string& identity, std::size_t agents);

enum class Protection { Sign, Encrypt };

struct InitOptions {
  std::string dir;
  std::size_t agents = 4;
  int days = 365;                             // validity of the certificates and permissions
  Protection protection = Protection::Encrypt;  // RTPS, discovery, liveliness and topic data
};
/// Writes the PKI with the openssl command-line tool; throws ConfigError.
void init(const InitOptions& o);

/// Checks identity's files in dir (readable, PEM, within their validity,
/// signed by DIR's CAs, key matching certificate, permissions granting what
/// the process needs among `agents` vehicles) and returns the paths for
/// dds::ParticipantOptions. Throws ConfigError naming the file and the fix.
dds::Security check(const std::string& dir, const std::string& identity, std::size_t agents);

/// The launcher's check of a secure run before it starts a process: every
/// identity's files (sim, planner, agent-0..agents-1), the domain (-1: the
/// launcher picks one) and the vendor mix. Returns "" or the one-line error.
std::string check_run(const std::string& dir, std::size_t agents, int domain, const std::vector<dds::Vendor>& vendors);

/// `kairos security ...` (argv[0] is "security"); returns the exit code.
int cli_main(int argc, char** argv);

}  // namespace kairos::security
