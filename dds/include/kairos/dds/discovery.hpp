// Static discovery of a known swarm ("peers"), the same on both vendors.
//
// By default every participant finds every other one by SPDP multicast, so
// each of N agents discovers all N + 2 participants of the run and their
// endpoints although it talks to three of them (the sim, the planner, a
// recorder). In peers mode every participant gets a fixed RTPS participant
// index (hence fixed unicast ports, 7400 + 250 d + 10 + 2 i, on both vendors)
// and announces itself by unicast only to the participants listed as its
// peers — for kairos run: the sim(s), the planner and the recorder. Those
// learn each agent from its announcement and answer it; agents never learn of
// each other. Nothing listens to multicast.
//
// The launcher passes the setting to its children in the environment:
//   KAIROS_DISCOVERY_INDEX  this process's participant index (0..max_participant_index)
//   KAIROS_DISCOVERY_PEERS  comma-separated INDEX@IPV4 (participant INDEX on host IPV4)
// Both unset: multicast discovery (the default). The backends apply it only to
// their own default configuration (not with CYCLONEDDS_URI / a Fast DDS XML
// profile, which rule).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace kairos::dds {

struct DiscoveryPeer {
  int index = 0;        ///< RTPS participant index on that host
  std::string address;  ///< IPv4 address, dotted quad
  bool operator==(const DiscoveryPeer& o) const { return index == o.index && address == o.address; }
};

struct StaticDiscovery {
  int index = 0;                     ///< this participant's index
  std::vector<DiscoveryPeer> peers;  ///< where it announces itself
};

inline constexpr const char* kDiscoveryIndexEnv = "KAIROS_DISCOVERY_INDEX";
inline constexpr const char* kDiscoveryPeersEnv = "KAIROS_DISCOVERY_PEERS";

/// The highest participant index whose two unicast ports (10 + 2 i and
/// 11 + 2 i above the domain's base 7400 + 250 d) stay inside the domain's
/// 250-port block and below 65536: 119 for small domain ids.
int max_participant_index(int domain_id);
/// The SPDP (metatraffic unicast) port of participant `index` in `domain_id`.
int discovery_port(int domain_id, int index);
/// The highest domain id whose ports (every index) lie below the kernel's
/// ephemeral port range (net.ipv4.ip_local_port_range; 100 for its default
/// 32768): above it any process's ephemeral socket may hold a fixed index's
/// port (seen: Fast DDS N = 64, index 40 of domain 165).
int max_domain_below_ephemeral_ports();

/// "1@10.0.0.2,0@127.0.0.1" -> peers; throws Error naming the bad item.
std::vector<DiscoveryPeer> parse_discovery_peers(const std::string& text);
/// The inverse of parse_discovery_peers.
std::string format_discovery_peers(const std::vector<DiscoveryPeer>& peers);

/// The environment's setting for a participant in `domain_id`: nullopt when
/// neither variable is set (multicast discovery). Throws Error (one line
/// naming the variable) when only one is set, or either is malformed, or
/// the index does not fit the domain's ports.
std::optional<StaticDiscovery> static_discovery_from_env(int domain_id);

/// Throws Error (one line naming the index, its ports and the fix) when a
/// UDP port of participant `index` in `domain_id` is already bound on this
/// host (another participant on the same domain holds that index).
void require_index_free(int domain_id, int index);

}  // namespace kairos::dds
