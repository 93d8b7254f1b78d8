#include "fastdds_qos.hpp"

#include "kairos/dds/transport.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <net/if.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include "kairos/dds/discovery.hpp"

namespace kairos::dds::fastdds {

namespace fd = eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return (v != nullptr && *v != '\0') ? v : nullptr;
}

Duration_t from_ns(std::int64_t ns) {
  return Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                    static_cast<std::uint32_t>(ns % 1'000'000'000));
}

Duration_t ms(std::int64_t v) { return from_ns(v * 1'000'000); }

// Locator with port 0: Fast DDS derives the SPDP ports (multicast port of the
// domain, or the unicast metatraffic ports of participant ids 0..range-1).
bool add_peer(eprosima::fastrtps::rtps::LocatorList_t& list, const std::string& addr) {
  Locator_t loc;
  loc.kind = LOCATOR_KIND_UDPv4;
  loc.port = 0;
  in_addr parsed{};
  if (inet_pton(AF_INET, addr.c_str(), &parsed) != 1 || !IPLocator::setIPv4(loc, addr)) return false;
  for (const auto& l : list) {
    if (l == loc) return true;
  }
  list.push_back(loc);
  return true;
}

// Participant ids whose unicast ports are valid for this domain: the metatraffic
// unicast port is portBase + domainIDGain * d + offsetd1 + participantIDGain * pid
// and the user unicast port (offsetd3) is one above; both must be <= 65535.
constexpr std::uint32_t kSocketBufferBytes = 4u << 20;

// True when some non-loopback interface is up and multicast capable: SPDP
// multicast then reaches every participant of the host, and the unicast
// localhost peers only speed up peers that ignore multicast (Cyclone answers a
// unicast SPDP at once), so a short participant-id range suffices.
bool have_multicast_interface() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return false;
  bool found = false;
  for (ifaddrs* i = list; i != nullptr; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    const unsigned flags = i->ifa_flags;
    if ((flags & IFF_UP) && (flags & IFF_MULTICAST) && !(flags & IFF_LOOPBACK)) found = true;
  }
  freeifaddrs(list);
  return found;
}

// Number of participant ids per unicast initial peer: KAIROS_FASTDDS_PEER_RANGE,
// else 16 when SPDP multicast is used (it works and the participant is not
// secure), else every id whose ports fit (<= 120).
std::uint32_t peer_range(const fd::DomainParticipantQos& q, int domain_id, bool secure) {
  const auto& p = q.wire_protocol().port;
  const std::int64_t base = std::int64_t{p.portBase} + std::int64_t{p.domainIDGain} * domain_id +
                            std::max(p.offsetd1, p.offsetd3);
  const std::int64_t gain = std::max<std::int64_t>(1, p.participantIDGain);
  std::int64_t n = (65535 - base) / gain + 1;
  n = std::clamp<std::int64_t>(n, 1, 120);
  std::int64_t want = (!secure && have_multicast_interface()) ? 16 : 120;
  if (const char* r = env("KAIROS_FASTDDS_PEER_RANGE")) {
    char* end = nullptr;
    const long v = std::strtol(r, &end, 10);
    if (end == r || *end != '\0' || v < 1) throw Error(std::string("fastdds: KAIROS_FASTDDS_PEER_RANGE: '") + r + "' is not a positive integer");
    want = v;
  }
  return static_cast<std::uint32_t>(std::min(n, want));
}

// ---- static discovery (kairos/dds/discovery.hpp) ----
// A fixed participant id (hence fixed ports), SPDP only by unicast to the
// listed peers (each at its participant's metatraffic unicast port, no port
// range), and no multicast listening: the builtin locators are one unicast
// ANY locator (every interface, this id's port). Not when the XML profile
// chose any of these itself.
void apply_static_discovery(fd::DomainParticipantQos& q, const fd::DomainParticipantQos& lib, int domain_id) {
  const std::optional<StaticDiscovery> sd = static_discovery_from_env(domain_id);
  if (!sd) return;
  auto& w = q.wire_protocol();
  auto& b = w.builtin;
  const auto& lb = lib.wire_protocol().builtin;
  if (!(b.initialPeersList == lb.initialPeersList) || w.participant_id != lib.wire_protocol().participant_id ||
      !(b.metatrafficUnicastLocatorList == lb.metatrafficUnicastLocatorList) ||
      !(b.metatrafficMulticastLocatorList == lb.metatrafficMulticastLocatorList))
    return;  // the user's XML profile rules
  require_index_free(domain_id, sd->index);
  w.participant_id = sd->index;
  for (const DiscoveryPeer& p : sd->peers) {
    if (p.index == sd->index && p.address == "127.0.0.1") continue;  // itself
    Locator_t loc;
    loc.kind = LOCATOR_KIND_UDPv4;
    IPLocator::setIPv4(loc, p.address);
    loc.port = static_cast<std::uint32_t>(discovery_port(domain_id, p.index));
    b.initialPeersList.push_back(loc);
  }
  Locator_t any;
  any.kind = LOCATOR_KIND_UDPv4;
  any.port = 0;  // Fast DDS fills in this participant id's metatraffic unicast port
  IPLocator::setIPv4(any, 0, 0, 0, 0);
  b.metatrafficUnicastLocatorList.push_back(any);
}

}  // namespace

void load_profiles_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    auto* f = fd::DomainParticipantFactory::get_instance();
    // Fast DDS 2.x reads FASTRTPS_DEFAULT_PROFILES_FILE and ./DEFAULT_FASTRTPS_PROFILES.xml.
    (void)f->load_profiles();
    // Fast DDS 3.x renamed the variable; honour it too when the 2.x one is unset.
    if (env("FASTRTPS_DEFAULT_PROFILES_FILE") == nullptr) {
      if (const char* file = env("FASTDDS_DEFAULT_PROFILES_FILE")) {
        (void)f->load_XML_profiles_file(file);
      }
    }
  });
}

// DDS Security through Fast DDS's builtin plugins (dds.sec.* participant properties).
static void set_security(fd::DomainParticipantQos& q, const Security& s) {
  auto& props = q.properties().properties();
  const auto set = [&](const std::string& name, const std::string& value) { props.emplace_back(name, value); };
  // Fast DDS 2.9 accepts only file:// URIs (PKIDH.cpp: "Unsupported URI format" for file:).
  const auto file = [](const std::string& path) { return "file://" + path; };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", file(s.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(s.identity_cert));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file(s.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(s.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", file(s.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", file(s.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

// --transport shm: Fast DDS's shared-memory transport beside UDPv4. Fast DDS
// then sends user data to a participant of this host through its shared-memory
// port and keeps UDP for discovery, other hosts and Cyclone peers. Its segments
// (/dev/shm/fastrtps_*) outlive a killed process; launch/src/shm.cpp removes
// them (`fastdds shm clean`). Data-sharing stays off (apply_common).
static void add_shm_transport(fd::DomainParticipantQos& q) {
  if (transport() != Transport::Shm) return;
  q.transport().user_transports.insert(q.transport().user_transports.begin(),
                                       std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
}

fd::DomainParticipantQos participant_qos(int domain_id, const ParticipantOptions& options) {
  load_profiles_once();
  fd::DomainParticipantQos q;
  fd::DomainParticipantFactory::get_instance()->get_default_participant_qos(q);
  const fd::DomainParticipantQos lib;  // Fast DDS defaults: what the XML did not touch
  q.name(options.name);

  // --- transports ---
  const bool xml_transport = !(q.transport().user_transports == lib.transport().user_transports &&
                               q.transport().use_builtin_transports == lib.transport().use_builtin_transports);
  const bool secure = options.security.enabled();
  const std::uint32_t range = peer_range(q, domain_id, secure);
  if (!xml_transport) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    udp->maxInitialPeersRange = range;
    // Discovery among dozens of participants on one host bursts well past the
    // 208 KiB kernel default and datagrams get dropped (missed SPDP => expired
    // leases); the kernel caps these at net.core.[rw]mem_max.
    udp->receiveBufferSize = kSocketBufferBytes;
    udp->sendBufferSize = kSocketBufferBytes;
    q.transport().use_builtin_transports = false;
    q.transport().user_transports.clear();
    q.transport().user_transports.push_back(udp);
    add_shm_transport(q);
  }

  // --- discovery (SPDP) ---
  auto& b = q.wire_protocol().builtin;
  const auto& lb = lib.wire_protocol().builtin;
  auto& d = b.discovery_config;
  const auto& ld = lb.discovery_config;
  // Peers from an XML profile or KAIROS_FASTDDS_PEERS mean hosts that
  // multicast may not reach (other subnets).
  const bool static_peers = static_discovery_from_env(domain_id).has_value();
  if (static_peers) apply_static_discovery(q, lib, domain_id);
  const bool user_peers = !static_peers && (!(b.initialPeersList == lb.initialPeersList) || env("KAIROS_FASTDDS_PEERS") != nullptr);
  // Secure: every metatraffic datagram (SPDP, SEDP, the authentication
  // handshakes) on the one unicast socket, no multicast listener. Fast DDS 2.9
  // runs SecurityManager::discovered_participant on whichever receive thread
  // got the SPDP (multicast or unicast), and its match_builtin_endpoints fills
  // one shared temporary proxy without a lock: two participants discovered at
  // once on the two threads can leave one's handshake reader unmatched, so
  // its handshake never completes (bench/FINDINGS.md "Fast DDS secure start";
  // docs/security.md). One socket means one thread and no race. Other hosts
  // are then reached only through KAIROS_FASTDDS_PEERS. (Static peers listen
  // on unicast only already.)
  const bool unicast_metatraffic = !static_peers && secure && b.metatrafficUnicastLocatorList == lb.metatrafficUnicastLocatorList &&
                                   b.metatrafficMulticastLocatorList == lb.metatrafficMulticastLocatorList;
  if (unicast_metatraffic) {
    Locator_t any;  // 0.0.0.0, port 0: every interface, the participant's metatraffic unicast port
    any.kind = LOCATOR_KIND_UDPv4;
    any.port = 0;
    b.metatrafficUnicastLocatorList.push_back(any);
  }
  if (!static_peers && b.initialPeersList == lb.initialPeersList) {
    // Multicast as by default, plus unicast localhost (and user peers): a peer
    // that does not listen to multicast is reached by the first announcements.
    // Unicast localhost first: Cyclone answers a unicast SPDP at once but not a
    // multicast one, so its unicast copy must arrive before the multicast one.
    add_peer(b.initialPeersList, "127.0.0.1");
    // The multicast peer needs its port set explicitly (SPDP multicast port of the
    // domain): with port 0 Fast DDS would expand it like a unicast peer.
    if (!unicast_metatraffic) {
      const auto& port = q.wire_protocol().port;
      Locator_t mc;
      mc.kind = LOCATOR_KIND_UDPv4;
      mc.port = port.getMulticastPort(static_cast<std::uint32_t>(domain_id));
      IPLocator::setIPv4(mc, 239, 255, 0, 1);
      b.initialPeersList.push_back(mc);
    }
    if (const char* peers = env("KAIROS_FASTDDS_PEERS")) {
      std::stringstream ss(peers);
      std::string item;
      while (std::getline(ss, item, ',')) {
        item.erase(0, item.find_first_not_of(" \t"));
        item.erase(item.find_last_not_of(" \t") + 1);
        if (!item.empty() && !add_peer(b.initialPeersList, item)) {
          throw Error("fastdds: KAIROS_FASTDDS_PEERS: '" + item + "' is not an IPv4 address");
        }
      }
    }
  }
  if (d.leaseDuration == ld.leaseDuration && d.leaseDuration_announcementperiod == ld.leaseDuration_announcementperiod) {
    // Default 20 s / 3 s: a killed peer would linger 20 s and a peer missing the
    // initial burst would wait up to 3 s. Secure: the 20 s lease stays. Fast DDS
    // 2.9 cannot re-authenticate a peer whose lease expired on one side only
    // (the other side, still authenticated, ignores the new handshake), and a
    // removal during the handshakes can deadlock its event thread; on a starved
    // host 5 s of silence happened during the secure start.
    d.leaseDuration = ms(secure ? 20000 : 5000);
    d.leaseDuration_announcementperiod = ms(1000);
  }
  if (b.avoid_builtin_multicast == lb.avoid_builtin_multicast && !user_peers && !unicast_metatraffic) {
    // Builtin traffic (SEDP, SPDP replies) goes out once by multicast instead of once per remote
    // participant by unicast: with N participants on a host that is N-1 times
    // fewer datagrams. Not with peers: a remote host behind a router advertises
    // the multicast locator too, and as soon as two of its participants share
    // it Fast DDS would send them SEDP by multicast, which the router drops
    // (endpoints of the second participant never match).
    b.avoid_builtin_multicast = false;
  }
  if (d.initial_announcements == ld.initial_announcements) {
    d.initial_announcements.count = 10;
    d.initial_announcements.period = ms(100);
  }
  if (secure) set_security(q, options.security);
  return q;
}

namespace {

constexpr std::int32_t kMaxInstances = 4096;        // vehicles / swarm chunks per topic (keep-last)
constexpr std::int32_t kKeepAllInstances = 256;     // instances of a keep-all (Stream) topic
constexpr std::int32_t kKeepAllPerInstance = 1024;  // unacknowledged samples per instance before write blocks

template <class Q>
void apply_common(const QosSpec& spec, Q& q) {
  q.reliability().kind = spec.reliable ? fd::RELIABLE_RELIABILITY_QOS : fd::BEST_EFFORT_RELIABILITY_QOS;
  q.reliability().max_blocking_time = from_ns(spec.max_blocking_ns);
  q.durability().kind = spec.transient_local ? fd::TRANSIENT_LOCAL_DURABILITY_QOS : fd::VOLATILE_DURABILITY_QOS;
  if (spec.keep_all) {
    q.history().kind = fd::KEEP_ALL_HISTORY_QOS;
    q.history().depth = 1;
  } else {
    q.history().kind = fd::KEEP_LAST_HISTORY_QOS;
    q.history().depth = std::max(1, spec.depth);
  }
  // Fast DDS's default resource limits allow only 10 instances (keys): kairos
  // topics carry one instance per vehicle (or swarm chunk). Finite limits: Fast
  // DDS 2.9's writer history derives its capacity as depth * max_instances, which
  // breaks (every write fails) with LENGTH_UNLIMITED instances.
  auto& rl = q.resource_limits();
  if (spec.keep_all) {
    // Keep-all (QosSpec::depth is meaningless). All three limits finite: Fast
    // DDS 2.9 requires max_samples unlimited as soon as one of the others is,
    // and its keyed writer history refuses every instance when max_instances is
    // unlimited. A writer blocks (up to max_blocking_time) once an instance has
    // kKeepAllPerInstance samples not yet acknowledged by some reader.
    rl.max_instances = kKeepAllInstances;
    rl.max_samples_per_instance = kKeepAllPerInstance;
    rl.max_samples = kKeepAllInstances * kKeepAllPerInstance;
  } else {
    rl.max_instances = kMaxInstances;
    rl.max_samples_per_instance = q.history().depth;
    rl.max_samples = q.history().depth * kMaxInstances;
  }
  rl.allocated_samples = std::min(rl.allocated_samples, 16);
  q.liveliness().kind = spec.liveliness_manual ? fd::MANUAL_BY_TOPIC_LIVELINESS_QOS : fd::AUTOMATIC_LIVELINESS_QOS;
  if (spec.liveliness_lease_ns > 0) {
    q.liveliness().lease_duration = from_ns(spec.liveliness_lease_ns);
  } else {
    q.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
  }
  // Keyed types cannot use data-sharing (and it would map /dev/shm segments).
  q.data_sharing().off();
}

}  // namespace

void apply(const QosSpec& spec, fd::DataWriterQos& q) {
  QosSpec w = spec;
  if (!w.keep_all && w.writer_depth > w.depth) w.depth = w.writer_depth;
  apply_common(w, q);
  if (spec.liveliness_lease_ns > 0) {
    // Assert twice per lease (the WLP message also serves Cyclone readers): a
    // killed writer is seen not alive <= lease + lease/2 after its last assertion.
    q.liveliness().announcement_period = from_ns(spec.liveliness_lease_ns / 2);
  } else {
    q.liveliness().announcement_period = eprosima::fastrtps::c_TimeInfinite;
  }
  q.representation().m_value.clear();
  q.representation().m_value.push_back(fd::XCDR_DATA_REPRESENTATION);
  // Default heartbeat period is 3 s: a lost reliable sample would wait that long.
  q.reliable_writer_qos().times.heartbeatPeriod = ms(100);
  q.reliable_writer_qos().times.initialHeartbeatDelay = ms(5);
}

void apply(const QosSpec& spec, fd::DataReaderQos& q) {
  apply_common(spec, q);
  q.type_consistency().representation.m_value.clear();
  q.type_consistency().representation.m_value.push_back(fd::XCDR_DATA_REPRESENTATION);
}

std::string describe(const fd::DomainParticipantQos& q) {
  std::ostringstream os;
  os << "fastdds participant '" << q.name() << "': transports="
     << (q.transport().use_builtin_transports ? "builtin(SHM+UDPv4)" : "") << q.transport().user_transports.size()
     << " user; peers=";
  for (const auto& l : q.wire_protocol().builtin.initialPeersList) os << IPLocator::ip_to_string(l) << ' ';
  const auto& d = q.wire_protocol().builtin.discovery_config;
  os << "lease=" << d.leaseDuration.seconds << '.' << d.leaseDuration.nanosec / 1000000 << "s";
  return os.str();
}

}  // namespace kairos::dds::fastdds
