#include "kairos/dds/discovery.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdint>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "kairos/dds/dds.hpp"

namespace kairos::dds {

namespace {

// RTPS well-known ports (DDSI-RTPS 2.x, 9.6.1.1): PB 7400, DG 250, PG 2, d1 10, d3 11.
constexpr int kPortBase = 7400;
constexpr int kDomainGain = 250;
constexpr int kParticipantGain = 2;
constexpr int kOffsetMetaUnicast = 10;
constexpr int kOffsetUserUnicast = 11;

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? v : nullptr;
}

bool parse_int(const std::string& s, int& out) {
  if (s.empty() || s.size() > 6) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  out = std::atoi(s.c_str());
  return true;
}

std::string trim(std::string s) {
  s.erase(0, s.find_first_not_of(" \t"));
  const auto e = s.find_last_not_of(" \t");
  s.erase(e == std::string::npos ? 0 : e + 1);
  return s;
}

}  // namespace

int max_participant_index(int domain_id) {
  const int base = kPortBase + kDomainGain * domain_id;
  const int by_port = (65535 - base - kOffsetUserUnicast) / kParticipantGain;
  const int by_block = (kDomainGain - 1 - kOffsetUserUnicast) / kParticipantGain;  // 119
  return std::min(by_port, by_block);
}

int discovery_port(int domain_id, int index) {
  return kPortBase + kDomainGain * domain_id + kOffsetMetaUnicast + kParticipantGain * index;
}

int max_domain_below_ephemeral_ports() {
  int low = 32768;
  if (FILE* f = std::fopen("/proc/sys/net/ipv4/ip_local_port_range", "r")) {
    int lo = 0, hi = 0;
    if (std::fscanf(f, "%d %d", &lo, &hi) == 2 && lo > 0) low = lo;
    std::fclose(f);
  }
  const int last_offset = kOffsetUserUnicast + kParticipantGain * max_participant_index(0);  // 249
  const int d = (low - 1 - kPortBase - last_offset) / kDomainGain;
  return std::clamp(d, 1, kMaxDomainId);
}

std::vector<DiscoveryPeer> parse_discovery_peers(const std::string& text) {
  std::vector<DiscoveryPeer> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    if (item.empty()) continue;
    const auto at = item.find('@');
    DiscoveryPeer p;
    in_addr parsed{};
    if (at == std::string::npos || !parse_int(item.substr(0, at), p.index) ||
        inet_pton(AF_INET, item.substr(at + 1).c_str(), &parsed) != 1)
      throw Error("'" + item + "' is not INDEX@IPV4 (a participant index at an IPv4 address, e.g. 0@10.0.0.2)");
    p.address = item.substr(at + 1);
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  }
  if (out.empty()) throw Error("'" + text + "' lists no peer (INDEX@IPV4, comma separated)");
  return out;
}

std::string format_discovery_peers(const std::vector<DiscoveryPeer>& peers) {
  std::string s;
  for (const DiscoveryPeer& p : peers) {
    if (!s.empty()) s += ',';
    s += std::to_string(p.index) + "@" + p.address;
  }
  return s;
}

std::optional<StaticDiscovery> static_discovery_from_env(int domain_id) {
  const char* index = env(kDiscoveryIndexEnv);
  const char* peers = env(kDiscoveryPeersEnv);
  if (index == nullptr && peers == nullptr) return std::nullopt;
  const std::string both = std::string(" (set both ") + kDiscoveryIndexEnv + " and " + kDiscoveryPeersEnv + ", or neither)";
  if (index == nullptr) throw Error(std::string(kDiscoveryPeersEnv) + " is set but " + kDiscoveryIndexEnv + " is not" + both);
  if (peers == nullptr) throw Error(std::string(kDiscoveryIndexEnv) + " is set but " + kDiscoveryPeersEnv + " is not" + both);
  StaticDiscovery d;
  const int max = max_participant_index(domain_id);
  if (!parse_int(index, d.index) || d.index > max)
    throw Error(std::string(kDiscoveryIndexEnv) + "='" + index + "' is not a participant index 0-" + std::to_string(max) +
                " (domain " + std::to_string(domain_id) + ")");
  try {
    d.peers = parse_discovery_peers(peers);
  } catch (const Error& e) {
    throw Error(std::string(kDiscoveryPeersEnv) + ": " + e.what());
  }
  for (const DiscoveryPeer& p : d.peers)
    if (p.index > max)
      throw Error(std::string(kDiscoveryPeersEnv) + ": participant index " + std::to_string(p.index) + " is above " +
                  std::to_string(max) + " (domain " + std::to_string(domain_id) + ")");
  return d;
}

void require_index_free(int domain_id, int index) {
  for (int port : {discovery_port(domain_id, index), discovery_port(domain_id, index) + 1}) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) return;  // cannot tell: the vendor reports its own failure
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    const bool taken = ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 && errno == EADDRINUSE;
    ::close(fd);
    if (taken)
      throw Error("static discovery: participant index " + std::to_string(index) + " (UDP port " + std::to_string(port) +
                  ") on domain " + std::to_string(domain_id) +
                  " is taken by another DDS participant on this host; give the run a domain of its own or use --discovery multicast");
  }
}

}  // namespace kairos::dds
