// The sharded sim's pure parts (sim/node/src/shard.hpp): which vehicles a
// shard flies, that a shard's World computes exactly what one World computes
// for those vehicles, the swarm samples it sends, and the exact min
// separation the launcher's merge recomputes.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "kairos/record/recorder.hpp"
#include "kairos/scenario/sim.hpp"
#include "kairos/wire/wire.hpp"
#include "shard.hpp"

namespace {

using kairos::sim_node::ShardSpec;
namespace msg = kairos::dds::msg;

bool same_vehicle(const msg::SwarmVehicle& a, const msg::SwarmVehicle& b) {
  return a.id == b.id && a.alive == b.alive && a.p_w == b.p_w && a.v_w == b.v_w && a.q_wb == b.q_wb && a.omega_b == b.omega_b;
}

std::vector<kairos::core::VehicleState> states(std::size_t n) {
  std::vector<kairos::core::VehicleState> xs(n);
  for (std::size_t i = 0; i < n; ++i) {
    xs[i].p_w = Eigen::Vector3d(0.1 * static_cast<double>(i), -0.2 * static_cast<double>(i), 1.0 + 1e-3 * static_cast<double>(i));
    xs[i].v_w = Eigen::Vector3d(1.0, 2.0, static_cast<double>(i));
  }
  return xs;
}

}  // namespace

TEST(Shard, ParseAcceptsSOfMAndNamesEveryBadSpec) {
  ShardSpec s;
  std::string e;
  ASSERT_TRUE(kairos::sim_node::parse_shard("1/3", 4, s, e)) << e;
  EXPECT_EQ(s.index, 1u);
  EXPECT_EQ(s.count, 3u);
  for (const char* bad : {"2/2", "0/0", "x", "1", "/2", "1/", "-1/2", "1/2/3", "0/5", " 0/2", "0/2 "}) {
    EXPECT_FALSE(kairos::sim_node::parse_shard(bad, 4, s, e)) << bad;
    EXPECT_NE(e.find("--shard"), std::string::npos) << e;
  }
}

TEST(Shard, TheShardsPartitionTheSwarm) {
  for (std::size_t n : {1u, 4u, 7u, 64u})
    for (std::size_t m = 1; m <= std::min<std::size_t>(n, 5); ++m) {
      std::vector<int> seen(n, 0);
      for (std::size_t s = 0; s < m; ++s) {
        const auto ids = kairos::sim_node::shard_ids({s, m}, n);
        EXPECT_FALSE(ids.empty());
        EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
        for (auto id : ids) {
          EXPECT_EQ(id % m, s);
          ++seen[id];
        }
      }
      EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), static_cast<std::ptrdiff_t>(n)) << n << " / " << m;
    }
}

// The exactness the byte identity rests on: vehicles 1 and 3 in a World of
// their own measure and move exactly as in the World of all four.
TEST(Shard, AShardsWorldComputesItsVehiclesBitForBitAsTheWholeWorld) {
  const auto s = kairos::scenario::load_sim(std::string(KAIROS_SCENARIO_DIR) + "/catch.yaml");
  const auto initial = kairos::scenario::initial_states(s, 4, 7);
  kairos::world::World all(kairos::scenario::world_config(s, initial, 7));
  const std::vector<std::uint32_t> ids{1, 3};
  kairos::world::World part(kairos::sim_node::shard_world(kairos::scenario::world_config(s, initial, 7), ids));
  ASSERT_EQ(part.size(), 2u);
  std::vector<kairos::core::Command> c_all(4), c_part(2);
  for (int k = 0; k < 2000; ++k) {
    const auto& m_all = all.measure();
    const auto& m_part = part.measure();
    for (std::size_t i = 0; i < 4; ++i) {
      c_all[i].thrust_n = 4.9 + 0.01 * static_cast<double>(i) + 1e-4 * k;
      c_all[i].torque_b = Eigen::Vector3d(1e-4, -2e-4, 3e-5 * static_cast<double>(i));
    }
    for (std::size_t j = 0; j < 2; ++j) {
      c_part[j] = c_all[ids[j]];
      ASSERT_EQ(m_part[j].p_w, m_all[ids[j]].p_w) << k;
      ASSERT_EQ(m_part[j].q_wb.coeffs(), m_all[ids[j]].q_wb.coeffs()) << k;
      ASSERT_EQ(m_part[j].omega_b, m_all[ids[j]].omega_b) << k;
      ASSERT_EQ(part.truth(j).p_w, all.truth(ids[j]).p_w) << k;
      ASSERT_EQ(part.truth(j).v_w, all.truth(ids[j]).v_w) << k;
    }
    all.step(c_all);
    part.step(c_part);
  }
}

TEST(Shard, OneShardSendsExactlyTheUnshardedChunks) {
  const std::size_t n = 70;
  const auto xs = states(n);
  std::vector<char> live(n, 1);
  live[33] = 0;
  const auto ids = kairos::sim_node::shard_ids({0, 1}, n);
  const auto got = kairos::sim_node::shard_swarm({0, 1}, n, ids, 40, 0.04, xs, live);
  ASSERT_EQ(got.size(), kairos::wire::swarm_chunks(n));
  for (std::size_t c = 0; c < got.size(); ++c) {
    const msg::SwarmState want = kairos::wire::to_swarm_chunk(static_cast<std::uint32_t>(c), 40, 0.04, xs, live);
    EXPECT_EQ(got[c].chunk, want.chunk);
    EXPECT_EQ(got[c].step, want.step);
    EXPECT_EQ(got[c].t_s, want.t_s);
    EXPECT_EQ(got[c].n_total, want.n_total);
    ASSERT_EQ(got[c].count, want.count);
    for (std::size_t j = 0; j < want.count; ++j) EXPECT_TRUE(same_vehicle(got[c].vehicles[j], want.vehicles[j])) << c << " " << j;
  }
}

TEST(Shard, ShardsSendEveryVehicleOnceUnderKeysNoOtherShardWrites) {
  const std::size_t n = 70, m = 3;
  const auto xs_all = states(n);
  std::set<std::uint32_t> keys, vehicles;
  for (std::size_t s = 0; s < m; ++s) {
    const auto ids = kairos::sim_node::shard_ids({s, m}, n);
    std::vector<kairos::core::VehicleState> xs;
    for (auto id : ids) xs.push_back(xs_all[id]);
    for (const msg::SwarmState& st : kairos::sim_node::shard_swarm({s, m}, n, ids, 0, 0.0, xs, std::vector<char>(ids.size(), 1))) {
      EXPECT_TRUE(keys.insert(st.chunk).second) << "key " << st.chunk << " written twice";
      EXPECT_EQ(st.n_total, n);
      for (std::size_t j = 0; j < st.count; ++j) {
        const auto& v = st.vehicles[j];
        EXPECT_TRUE(vehicles.insert(v.id).second);
        EXPECT_TRUE(same_vehicle(v, kairos::wire::to_swarm_vehicle(v.id, true, xs_all[v.id])));
      }
    }
  }
  EXPECT_EQ(vehicles.size(), n);
}

TEST(Shard, MinPairwiseDistanceIsExactAndIndependentOfOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<std::pair<double, std::size_t>> scratch;
  for (std::size_t n : {2u, 5u, 16u, 17u, 64u}) {
    std::vector<Eigen::Vector3d> p(n);
    for (auto& x : p) x = Eigen::Vector3d(u(rng), u(rng), u(rng));
    double brute = kairos::record::kUnlimited;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) brute = std::min(brute, (p[i] - p[j]).norm());
    EXPECT_EQ(kairos::record::min_pairwise_distance(p, kairos::record::kUnlimited, scratch), brute) << n;
    std::shuffle(p.begin(), p.end(), rng);  // another shard order
    EXPECT_EQ(kairos::record::min_pairwise_distance(p, kairos::record::kUnlimited, scratch), brute) << n;
    EXPECT_EQ(kairos::record::min_pairwise_distance(p, brute / 2, scratch), brute / 2) << n;
  }
}
