// Static discovery: the RTPS port arithmetic, peer lists, and what `kairos
// run` chooses and hands each child (launch/src/discovery_plan.hpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "discovery_plan.hpp"
#include "kairos/dds/dds.hpp"
#include "kairos/dds/discovery.hpp"

namespace kd = kairos::dds;
using kairos::launch::DiscoveryPlan;
using kairos::launch::DiscoveryRequest;
using kairos::launch::discovery_env;
using kairos::launch::plan_discovery;

namespace {
DiscoveryRequest request(std::size_t agents) {
  DiscoveryRequest r;
  r.agents = agents;
  r.domain = 7;
  return r;
}
DiscoveryPlan plan(const DiscoveryRequest& r, std::string* err) {
  for (const char* n : {"CYCLONEDDS_URI", "FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE"}) ::unsetenv(n);
  return plan_discovery(r, err);
}
}  // namespace

TEST(DiscoveryPorts, RtpsPortMappingAndTheDomainsIndexRange) {
  EXPECT_EQ(kd::discovery_port(0, 0), 7410);   // PB + d1
  EXPECT_EQ(kd::discovery_port(1, 3), 7666);   // + DG, + 2 * index
  EXPECT_EQ(kd::max_participant_index(0), 119);  // 11 + 2 * 119 = 249: the last port of the 250-port block
  // Domain 232: base 65400, user unicast 65411 + 2 i <= 65535 -> i <= 62.
  EXPECT_EQ(kd::max_participant_index(232), 62);
  EXPECT_LE(kd::discovery_port(232, 62) + 1, 65535);
}

TEST(DiscoveryPorts, TheFreshDomainOfAPeersRunLiesBelowTheEphemeralPorts) {
  int low = 32768, hi = 0;
  if (FILE* f = std::fopen("/proc/sys/net/ipv4/ip_local_port_range", "r")) {
    ASSERT_EQ(std::fscanf(f, "%d %d", &low, &hi), 2);
    std::fclose(f);
  }
  const int d = kd::max_domain_below_ephemeral_ports();
  EXPECT_LT(kd::discovery_port(d, kd::max_participant_index(d)) + 1, low);  // every port of domain d
  if (d < kd::kMaxDomainId) {  // the largest such
    EXPECT_GE(kd::discovery_port(d + 1, kd::max_participant_index(d + 1)) + 1, low);
  }
}

TEST(DiscoveryPeers, ParseFormatRoundTripAndOneLineErrors) {
  const auto p = kd::parse_discovery_peers(" 0@127.0.0.1, 3@10.0.0.2,0@127.0.0.1");
  ASSERT_EQ(p.size(), 2u);  // the duplicate dropped
  EXPECT_EQ(p[1].index, 3);
  EXPECT_EQ(p[1].address, "10.0.0.2");
  EXPECT_EQ(kd::format_discovery_peers(p), "0@127.0.0.1,3@10.0.0.2");
  for (const char* bad : {"127.0.0.1", "x@127.0.0.1", "1@host", "1@10.0.0.300", "-1@10.0.0.1", ""})
    EXPECT_THROW(kd::parse_discovery_peers(bad), kd::Error) << bad;
}

TEST(DiscoveryPeers, EnvironmentNeedsBothVariablesAndIndicesThatFit) {
  ::unsetenv(kd::kDiscoveryIndexEnv);
  ::unsetenv(kd::kDiscoveryPeersEnv);
  EXPECT_FALSE(kd::static_discovery_from_env(7).has_value());
  ::setenv(kd::kDiscoveryIndexEnv, "4", 1);
  EXPECT_THROW(kd::static_discovery_from_env(7), kd::Error);
  ::setenv(kd::kDiscoveryPeersEnv, "0@127.0.0.1,1@127.0.0.1", 1);
  const auto d = kd::static_discovery_from_env(7);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->index, 4);
  EXPECT_EQ(d->peers.size(), 2u);
  ::setenv(kd::kDiscoveryIndexEnv, "63", 1);
  EXPECT_THROW(kd::static_discovery_from_env(232), kd::Error);  // above 62
  ::unsetenv(kd::kDiscoveryIndexEnv);
  ::unsetenv(kd::kDiscoveryPeersEnv);
}

TEST(DiscoveryPlan, AutoChoosesPeersOnlyForARunOnItsOwnDomainOrWithPeers) {
  std::string err;
  EXPECT_TRUE(plan(request(64), &err).peers) << err;
  DiscoveryRequest r = request(64);
  r.domain_given = true;
  EXPECT_FALSE(plan(r, &err).peers);  // tools may join a given domain
  r.hosts = "10.0.0.1,10.0.0.2";
  EXPECT_TRUE(plan(r, &err).peers);
  r = request(2);
  r.multi_host = true;
  r.domain_given = true;
  EXPECT_FALSE(plan(r, &err).peers);  // --only: the other hosts unknown
  r = request(2);
  r.secure = true;
  EXPECT_FALSE(plan(r, &err).peers);
  r = request(117);  // 1 + 2 + 117 = 120 participants: indices 0-119 fit
  EXPECT_TRUE(plan(r, &err).peers);
  r = request(118);
  EXPECT_FALSE(plan(r, &err).peers);
  EXPECT_TRUE(err.empty());
  r.mode = "peers";
  plan(r, &err);
  EXPECT_NE(err.find("121 participants need indices up to 120"), std::string::npos) << err;
  ::setenv("CYCLONEDDS_URI", "<CycloneDDS/>", 1);
  r = request(2);
  EXPECT_FALSE(plan_discovery(r, &err).peers);  // the user's configuration rules
  ::unsetenv("CYCLONEDDS_URI");
}

TEST(DiscoveryPlan, AgentsAnnounceToTheInfrastructureOnlyAndInfrastructureToAll) {
  std::string err;
  DiscoveryRequest r = request(3);
  r.sims = 2;
  r.hosts = "10.0.0.1,10.0.0.2";
  const DiscoveryPlan p = plan(r, &err);
  ASSERT_TRUE(p.peers) << err;
  EXPECT_EQ(kairos::launch::sim_participant_index(p, 1), 1u);
  EXPECT_EQ(kairos::launch::planner_participant_index(p), 2u);
  EXPECT_EQ(kairos::launch::recorder_participant_index(p), 3u);
  EXPECT_EQ(kairos::launch::agent_participant_index(p, 0), 4u);
  const auto agent = discovery_env(p, 5, false);
  ASSERT_EQ(agent.size(), 2u);
  EXPECT_EQ(agent[0], "KAIROS_DISCOVERY_INDEX=5");
  EXPECT_EQ(agent[1],
            "KAIROS_DISCOVERY_PEERS=0@10.0.0.1,1@10.0.0.1,2@10.0.0.1,3@10.0.0.1,0@10.0.0.2,1@10.0.0.2,2@10.0.0.2,3@10.0.0.2");
  const auto sim = discovery_env(p, 0, true);
  EXPECT_EQ(kd::parse_discovery_peers(sim[1].substr(sim[1].find('=') + 1)).size(), 2u * 7u);  // indices 0-6 on both hosts
  // On one host a process does not list itself.
  const DiscoveryPlan one = plan(request(1), &err);
  EXPECT_EQ(discovery_env(one, 0, true)[1], "KAIROS_DISCOVERY_PEERS=1@127.0.0.1,2@127.0.0.1,3@127.0.0.1");
  EXPECT_TRUE(discovery_env(plan([] { DiscoveryRequest q = request(1); q.mode = "multicast"; return q; }(), &err), 0, true).empty());
}
