// kairos-bench-secure-start-fastdds: one secure Fast DDS participant and
// nothing else (no topic, no kairos code), for measuring how long the DDS
// Security start-up of N participants on one host takes with the vendor alone.
//
// It joins DOMAIN with the builtin plugins (PKI-DH, Access-Permissions,
// AES-GCM-GMAC) and the files of IDENTITY in DIR (the layout of `kairos
// security init`), counts the remote participants that authenticated and
// that discovery reported, and prints one line when it has PEERS of each:
//   secure-start identity=I authorized=K discovered=K ms=T
// It then stays --linger-ms so that the others can finish too. Exit 0 when all
// were authorized and discovered, 4 on timeout (with the counts), 2 when the
// participant cannot be created.
//
// The defaults are the plain kairos discovery (SPDP by multicast and the
// localhost peers, dds/fastdds/src/fastdds_qos.cpp), which secure participants
// used before; --unicast-only is what a secure kairos participant uses now.
// Each setting can be varied on its own:
//   --lease-ms/--announce-ms  SPDP lease duration and announcement period
//   --initial N/--initial-ms  SPDP initial announcements
//   --no-builtin-multicast    avoid_builtin_multicast = true
//   --peer-range N            UDP maxInitialPeersRange of the localhost peer
//   --plain                   no DDS Security at all (the baseline)
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace fd = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;

namespace {

double since_start_ms();

// One stderr line per discovery/authentication event (--events): when and what.
bool g_events = false;
void event(const char* what, const GUID_t& g) {
  if (!g_events) return;
  std::fprintf(stderr, "%9.1f ms %s ", since_start_ms(), what);
  for (int i = 0; i < 12; ++i) std::fprintf(stderr, "%02x", g.guidPrefix.value[i]);
  std::fprintf(stderr, "\n");
}

struct Counts : fd::DomainParticipantListener {
  std::mutex m;
  std::set<GUID_t> authorized, discovered;
  std::atomic<int> unauthorized{0}, dropped{0};

  void on_participant_discovery(fd::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    std::lock_guard<std::mutex> l(m);
    static const char* names[] = {"discovered", "changed", "removed", "dropped", "ignored"};
    event(names[static_cast<int>(info.status) % 5], info.info.m_guid);
    if (info.status == S::DISCOVERED_PARTICIPANT) discovered.insert(info.info.m_guid);
    if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      ++dropped;  // a peer that finished and left still counts: it was authorized and discovered
    }
  }
  void onParticipantAuthentication(fd::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    using A = eprosima::fastrtps::rtps::ParticipantAuthenticationInfo;
    std::lock_guard<std::mutex> l(m);
    event(info.status == A::AUTHORIZED_PARTICIPANT ? "authorized" : "unauthorized", info.guid);
    if (info.status == A::AUTHORIZED_PARTICIPANT) authorized.insert(info.guid);
    else ++unauthorized;
  }
};

eprosima::fastrtps::Duration_t ms(long v) {
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(v / 1000), static_cast<std::uint32_t>((v % 1000) * 1000000));
}

const auto g_t0 = std::chrono::steady_clock::now();
double since_start_ms() { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - g_t0).count(); }

}  // namespace

int main(int argc, char** argv) {
  std::string dir, identity;
  int domain = 0, peers = 1;
  long timeout_ms = 60000, linger_ms = 3000, lease_ms = 5000, announce_ms = 1000, initial = 10, initial_ms = 100;
  long peer_range = 16;
  bool builtin_multicast = true, plain = false, unicast_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) { std::fprintf(stderr, "%s needs a value\n", a.c_str()); std::exit(3); }
      return argv[++i];
    };
    if (a == "--dir") dir = next();
    else if (a == "--identity") identity = next();
    else if (a == "--domain") domain = std::atoi(next());
    else if (a == "--peers") peers = std::atoi(next());
    else if (a == "--timeout-ms") timeout_ms = std::atol(next());
    else if (a == "--linger-ms") linger_ms = std::atol(next());
    else if (a == "--lease-ms") lease_ms = std::atol(next());
    else if (a == "--announce-ms") announce_ms = std::atol(next());
    else if (a == "--initial") initial = std::atol(next());
    else if (a == "--initial-ms") initial_ms = std::atol(next());
    else if (a == "--peer-range") peer_range = std::atol(next());
    else if (a == "--no-builtin-multicast") builtin_multicast = false;
    else if (a == "--unicast-only") unicast_only = true;
    else if (a == "--plain") plain = true;
    else if (a == "--events") g_events = true;
    else { std::fprintf(stderr, "unknown option %s\n", a.c_str()); return 3; }
  }
  if ((!plain && (dir.empty() || identity.empty())) || peers < 1) {
    std::fprintf(stderr, "usage: %s --dir DIR --identity I --domain D --peers N [options]\n", argv[0]);
    return 3;
  }

  auto* factory = fd::DomainParticipantFactory::get_instance();
  fd::DomainParticipantQos q;
  factory->get_default_participant_qos(q);
  q.name(identity.empty() ? "plain" : identity);
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->maxInitialPeersRange = static_cast<std::uint32_t>(peer_range);
  udp->receiveBufferSize = 4u << 20;
  udp->sendBufferSize = 4u << 20;
  q.transport().use_builtin_transports = false;
  q.transport().user_transports.push_back(udp);
  auto& b = q.wire_protocol().builtin;
  {
    eprosima::fastrtps::rtps::Locator_t lo;
    lo.kind = LOCATOR_KIND_UDPv4;
    lo.port = 0;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(lo, "127.0.0.1");
    b.initialPeersList.push_back(lo);
  }
  if (unicast_only) {
    // Metatraffic (SPDP, SEDP, the handshakes) on one unicast socket only: no multicast
    // listener, so one receive thread handles every participant announcement.
    eprosima::fastrtps::rtps::Locator_t any;
    any.kind = LOCATOR_KIND_UDPv4;
    any.port = 0;
    b.metatrafficUnicastLocatorList.push_back(any);
    builtin_multicast = false;
  } else {
    eprosima::fastrtps::rtps::Locator_t mc;
    mc.kind = LOCATOR_KIND_UDPv4;
    mc.port = q.wire_protocol().port.getMulticastPort(static_cast<std::uint32_t>(domain));
    eprosima::fastrtps::rtps::IPLocator::setIPv4(mc, 239, 255, 0, 1);
    b.initialPeersList.push_back(mc);
  }
  b.avoid_builtin_multicast = !builtin_multicast;
  b.discovery_config.leaseDuration = ms(lease_ms);
  b.discovery_config.leaseDuration_announcementperiod = ms(announce_ms);
  b.discovery_config.initial_announcements.count = static_cast<std::uint32_t>(initial);
  b.discovery_config.initial_announcements.period = ms(initial_ms);
  if (!plain) {
    auto& p = q.properties().properties();
    const auto f = [&](const std::string& rel) { return "file://" + dir + "/" + rel; };
    p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", f("identity_ca.pem"));
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", f(identity + "/cert.pem"));
    p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", f(identity + "/key.pem"));
    p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", f("permissions_ca.pem"));
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", f("governance.p7s"));
    p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", f(identity + "/permissions.p7s"));
    p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  }

  Counts counts;
  if (g_events) std::fprintf(stderr, "%9.1f ms creating participant %s\n", since_start_ms(), q.name().c_str());
  const auto t0 = std::chrono::steady_clock::now();
  fd::DomainParticipant* part = factory->create_participant(domain, q, &counts, fd::StatusMask::none());
  if (part == nullptr) {
    std::fprintf(stderr, "secure-start identity=%s: create_participant failed\n", identity.c_str());
    return 2;
  }
  if (g_events) {
    const auto& g = part->guid();
    std::fprintf(stderr, "%9.1f ms created, guid prefix ", since_start_ms());
    for (int i = 0; i < 12; ++i) std::fprintf(stderr, "%02x", g.guidPrefix.value[i]);
    std::fprintf(stderr, "\n");
  }
  const int others = peers - 1;
  auto elapsed = [&] { return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(); };
  int rc = 4;
  while (elapsed() < static_cast<double>(timeout_ms)) {
    std::size_t na = 0, nd = 0;
    {
      std::lock_guard<std::mutex> l(counts.m);
      na = counts.authorized.size();
      nd = counts.discovered.size();
    }
    if ((plain || static_cast<int>(na) >= others) && static_cast<int>(nd) >= others) {
      std::printf("secure-start identity=%s authorized=%zu discovered=%zu ms=%.1f\n", q.name().c_str(), na, nd, elapsed());
      std::fflush(stdout);
      rc = 0;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (rc != 0) {
    std::lock_guard<std::mutex> l(counts.m);
    std::printf("secure-start identity=%s TIMEOUT authorized=%zu discovered=%zu unauthorized=%d dropped=%d ms=%.1f\n",
                q.name().c_str(), counts.authorized.size(), counts.discovered.size(), counts.unauthorized.load(),
                counts.dropped.load(), elapsed());
    std::fflush(stdout);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(linger_ms));
  {
    std::lock_guard<std::mutex> l(counts.m);
    std::printf("secure-start identity=%s end authorized=%zu discovered=%zu unauthorized=%d dropped=%d ms=%.1f\n",
                q.name().c_str(), counts.authorized.size(), counts.discovered.size(), counts.unauthorized.load(),
                counts.dropped.load(), elapsed());
  }
  // No delete_participant: Fast DDS 2.9.1 can deadlock in it while a peer is
  // being removed (bench/FINDINGS.md "Fast DDS secure start"); the peers see
  // this one leave by its lease instead.
  std::fflush(stdout);
  std::_Exit(rc);
}
