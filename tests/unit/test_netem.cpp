// kairos-netem's pure impairment model: delay queue, loss decision, token bucket.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kairos/net/netem.hpp"

using namespace kairos::net;

namespace {
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;
}  // namespace

TEST(NetemRng, DeterministicPerSeedAndUniformInRange) {
  Rng a(7), b(7), c(8);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    if (x != c.next()) differs = true;
  }
  EXPECT_TRUE(differs);
  Rng r(1);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.01);
  std::int64_t lo = 0, hi = 0;
  for (int i = 0; i < 10000; ++i) {
    const auto s = r.symmetric(3);
    lo = std::min(lo, s);
    hi = std::max(hi, s);
  }
  EXPECT_EQ(lo, -3);
  EXPECT_EQ(hi, 3);
  EXPECT_EQ(r.symmetric(0), 0);
}

TEST(NetemDelayQueue, OrdersByTimeThenInsertion) {
  DelayQueue<int> q;
  q.push(30, 1, 10);
  q.push(10, 2, 10);
  q.push(20, 3, 10);
  q.push(10, 4, 10);
  EXPECT_EQ(q.size(), 4u);
  EXPECT_EQ(q.bytes(), 40);
  EXPECT_EQ(q.next_release_ns(), 10);
  EXPECT_FALSE(q.due(9));
  ASSERT_TRUE(q.due(10));
  EXPECT_EQ(q.pop(), 2);
  EXPECT_EQ(q.pop(), 4);  // same time: insertion order
  EXPECT_FALSE(q.due(19));
  EXPECT_EQ(q.pop(), 3);
  EXPECT_EQ(q.pop(), 1);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.bytes(), 0);
}

TEST(NetemImpairment, NoImpairmentForwardsImmediately) {
  Impairment imp({}, 1);
  for (int i = 0; i < 1000; ++i) {
    const auto a = imp.admit(i * kMs, 100, 0, 0);
    ASSERT_EQ(a.verdict, Verdict::Forward);
    EXPECT_EQ(a.release_ns, i * kMs);
  }
}

TEST(NetemImpairment, FixedDelayAppliesExactly) {
  DirectionConfig c;
  c.delay_ns = 5 * kMs;
  Impairment imp(c, 1);
  for (int i = 0; i < 100; ++i) {
    const auto a = imp.admit(1000 + i * 37, 1500, 0, 0);
    ASSERT_EQ(a.verdict, Verdict::Forward);
    EXPECT_EQ(a.release_ns, 1000 + i * 37 + 5 * kMs);
  }
}

TEST(NetemImpairment, LossRateMatchesAndIsSeeded) {
  DirectionConfig c;
  c.loss = 0.01;
  auto run = [&](std::uint64_t seed) {
    Impairment imp(c, seed);
    std::vector<int> lost;
    for (int i = 0; i < 200000; ++i) {
      if (imp.admit(i, 100, 0, 0).verdict == Verdict::DropLoss) lost.push_back(i);
    }
    return lost;
  };
  const auto a = run(42), b = run(42), d = run(43);
  EXPECT_EQ(a, b);  // same seed: the same frames are lost
  EXPECT_NE(a, d);
  EXPECT_NEAR(static_cast<double>(a.size()) / 200000.0, 0.01, 0.001);
  // Loss 0 and 1 are exact.
  c.loss = 0.0;
  Impairment none(c, 1);
  c.loss = 1.0;
  Impairment all(c, 1);
  for (int i = 0; i < 10000; ++i) {
    EXPECT_EQ(none.admit(i, 1, 0, 0).verdict, Verdict::Forward);
    EXPECT_EQ(all.admit(i, 1, 0, 0).verdict, Verdict::DropLoss);
  }
}

TEST(NetemImpairment, LossPatternIndependentOfJitter) {
  DirectionConfig c;
  c.loss = 0.05;
  DirectionConfig j = c;
  j.jitter_ns = 2 * kMs;
  j.delay_ns = 5 * kMs;
  Impairment a(c, 9), b(j, 9);
  for (int i = 0; i < 20000; ++i) {
    EXPECT_EQ(a.admit(i * kMs, 100, 0, 0).verdict == Verdict::DropLoss,
              b.admit(i * kMs, 100, 0, 0).verdict == Verdict::DropLoss);
  }
}

TEST(NetemImpairment, JitterBoundedMeanAtDelayFifoByDefault) {
  DirectionConfig c;
  c.delay_ns = 5 * kMs;
  c.jitter_ns = 1 * kMs;
  Impairment fifo(c, 3);
  std::int64_t prev = 0;
  double sum = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const std::int64_t now = i * 10 * kMs;  // sparse: FIFO clamping never bites
    const auto a = fifo.admit(now, 100, 0, 0);
    const std::int64_t d = a.release_ns - now;
    ASSERT_GE(d, 4 * kMs);
    ASSERT_LE(d, 6 * kMs);
    ASSERT_GE(a.release_ns, prev);
    prev = a.release_ns;
    sum += static_cast<double>(d);
  }
  EXPECT_NEAR(sum / n / kMs, 5.0, 0.02);

  // Dense traffic: FIFO keeps release times monotone; --reorder does not.
  Impairment f2(c, 3);
  c.reorder = true;
  Impairment r2(c, 3);
  std::int64_t pf = 0, pr = 0;
  bool reordered = false;
  for (int i = 0; i < 1000; ++i) {
    const std::int64_t now = i * 100'000;  // 0.1 ms apart, jitter 1 ms
    const auto a = f2.admit(now, 100, 0, 0);
    const auto b = r2.admit(now, 100, 0, 0);
    ASSERT_GE(a.release_ns, pf);
    pf = a.release_ns;
    if (b.release_ns < pr) reordered = true;
    pr = b.release_ns;
  }
  EXPECT_TRUE(reordered);
}

TEST(NetemImpairment, JitterLargerThanDelayClampsAtZero) {
  DirectionConfig c;
  c.delay_ns = 1 * kMs;
  c.jitter_ns = 3 * kMs;
  c.reorder = true;
  Impairment imp(c, 5);
  for (int i = 0; i < 5000; ++i) {
    const std::int64_t now = i * kMs;
    EXPECT_GE(imp.admit(now, 100, 0, 0).release_ns, now);
  }
}

TEST(NetemTokenBucket, BurstThenRate) {
  // 1 Mbit/s = 125000 B/s; 1000-byte frames leave every 8 ms once the 3000-byte burst is spent.
  TokenBucket tb(125000.0, 3000);
  EXPECT_EQ(tb.reserve(0, 1000), 0);
  EXPECT_EQ(tb.reserve(0, 1000), 0);
  EXPECT_EQ(tb.reserve(0, 1000), 0);
  EXPECT_EQ(tb.reserve(0, 1000), 8 * kMs);
  EXPECT_EQ(tb.reserve(0, 1000), 16 * kMs);
  // After a long idle time the bucket is full again (capped at the burst).
  EXPECT_EQ(tb.reserve(10 * kS, 1000), 10 * kS);
  EXPECT_EQ(tb.reserve(10 * kS, 1000), 10 * kS);
  EXPECT_EQ(tb.reserve(10 * kS, 1000), 10 * kS);
  EXPECT_EQ(tb.reserve(10 * kS, 1000), 10 * kS + 8 * kMs);
  // peek does not reserve.
  EXPECT_EQ(tb.peek(10 * kS, 1000), 10 * kS + 16 * kMs);
  EXPECT_EQ(tb.peek(10 * kS, 1000), 10 * kS + 16 * kMs);
}

TEST(NetemTokenBucket, LongRunRateMatches) {
  TokenBucket tb(1e6 / 8, 3028);  // 1 Mbit/s
  std::int64_t last = 0;
  const int frames = 2000;
  for (int i = 0; i < frames; ++i) last = tb.reserve(0, 1500);
  // 3 MB at 125 kB/s: ~24 s minus the initial burst.
  const double expect_s = (frames * 1500.0 - 3028.0) / 125000.0;
  EXPECT_NEAR(static_cast<double>(last) / kS, expect_s, 0.01);
}

TEST(NetemTokenBucket, OversizedFrameWaitsForFullBucket) {
  TokenBucket tb(1000.0, 100);  // 1000 B/s, 100-byte bucket
  EXPECT_EQ(tb.reserve(0, 500), 0);  // full bucket: let through, tokens -> -400
  // The next frame needs its 50 bytes: (50 + 400) / 1000 s.
  EXPECT_EQ(tb.reserve(0, 50), 450 * kMs);
}

TEST(NetemImpairment, RateLimitAndBacklogDrop) {
  DirectionConfig c;
  c.rate_bits_per_s = 8e6;  // 1 MB/s
  c.burst_bytes = 1000;
  c.max_backlog_ns = 10 * kMs;
  c.delay_ns = 2 * kMs;
  Impairment imp(c, 1);
  int forwarded = 0, backlog = 0;
  std::int64_t last = 0;
  for (int i = 0; i < 100; ++i) {
    const auto a = imp.admit(0, 1000, 0, 0);  // 100 kB at once
    if (a.verdict == Verdict::Forward) {
      ++forwarded;
      EXPECT_GE(a.release_ns, last);
      last = a.release_ns;
    } else {
      EXPECT_EQ(a.verdict, Verdict::DropBacklog);
      ++backlog;
    }
  }
  // The burst, then one frame per ms up to the 10 ms backlog.
  EXPECT_EQ(forwarded, 11);
  EXPECT_EQ(backlog, 89);
  EXPECT_EQ(last, 10 * kMs + 2 * kMs);
}

TEST(NetemImpairment, QueueLimitsDrop) {
  DirectionConfig c;
  c.limit_frames = 3;
  c.limit_bytes = 1000;
  Impairment imp(c, 1);
  EXPECT_EQ(imp.admit(0, 100, 2, 0).verdict, Verdict::Forward);
  EXPECT_EQ(imp.admit(0, 100, 3, 0).verdict, Verdict::DropQueue);
  EXPECT_EQ(imp.admit(0, 100, 0, 950).verdict, Verdict::DropQueue);
  EXPECT_EQ(imp.admit(0, 100, 0, 900).verdict, Verdict::Forward);
}

TEST(NetemLink, CountersAndRelease) {
  DirectionConfig c;
  c.delay_ns = 5 * kMs;
  c.loss = 0.1;
  c.limit_frames = 50;
  Link<int> link(c, 11);
  int offered = 0;
  for (int i = 0; i < 100; ++i) {
    link.offer(i * 100'000, 64, i);  // 100 frames in 10 ms: at most ~50 queued
    ++offered;
  }
  const auto& k = link.counters();
  EXPECT_EQ(k.received, 100u);
  EXPECT_GT(k.dropped_loss, 0u);
  EXPECT_EQ(k.dropped_queue + k.dropped_loss + link.queued(), 100u);
  EXPECT_LE(k.max_queue_frames, 50u);
  EXPECT_FALSE(link.due(5 * kMs - 1));
  std::vector<int> out;
  std::int64_t t = 0;
  while (!link.empty()) {
    t = link.next_release_ns();
    while (link.due(t)) out.push_back(link.pop(t));
  }
  EXPECT_TRUE(std::is_sorted(out.begin(), out.end()));
  EXPECT_EQ(k.forwarded, out.size());
  EXPECT_EQ(k.delayed, out.size());
  EXPECT_EQ(k.bytes_forwarded, 64u * out.size());
  link.count_tx_drop();
  EXPECT_EQ(k.forwarded, out.size() - 1);
  EXPECT_EQ(k.dropped_tx, 1u);
  link.offer(t, 64, 999);
  link.discard_all();
  EXPECT_TRUE(link.empty());
  EXPECT_LE(k.discarded, 1u);
}

TEST(NetemLink, DirectionsAreIndependent) {
  DirectionConfig ab, ba;
  ab.delay_ns = 5 * kMs;
  ba.delay_ns = 1 * kMs;
  ba.loss = 1.0;
  Link<int> l1(ab, 1), l2(ba, 2);
  EXPECT_EQ(l1.offer(0, 10, 1), Verdict::Forward);
  EXPECT_EQ(l2.offer(0, 10, 1), Verdict::DropLoss);
  EXPECT_EQ(l1.next_release_ns(), 5 * kMs);
  EXPECT_TRUE(l2.empty());
}

TEST(NetemParse, DurationsProbabilitiesRates) {
  std::int64_t ns = -1;
  EXPECT_TRUE(parse_duration_ns("5ms", ns));
  EXPECT_EQ(ns, 5 * kMs);
  EXPECT_TRUE(parse_duration_ns("5", ns));
  EXPECT_EQ(ns, 5 * kMs);
  EXPECT_TRUE(parse_duration_ns("200us", ns));
  EXPECT_EQ(ns, 200'000);
  EXPECT_TRUE(parse_duration_ns("1.5s", ns));
  EXPECT_EQ(ns, 1'500'000'000);
  EXPECT_TRUE(parse_duration_ns("0", ns));
  EXPECT_EQ(ns, 0);
  EXPECT_FALSE(parse_duration_ns("-1ms", ns));
  EXPECT_FALSE(parse_duration_ns("5 parsecs", ns));
  EXPECT_FALSE(parse_duration_ns("", ns));
  double p = -1;
  EXPECT_TRUE(parse_probability("1%", p));
  EXPECT_DOUBLE_EQ(p, 0.01);
  EXPECT_TRUE(parse_probability("0.25", p));
  EXPECT_DOUBLE_EQ(p, 0.25);
  EXPECT_FALSE(parse_probability("150%", p));
  EXPECT_FALSE(parse_probability("x", p));
  double r = -1;
  EXPECT_TRUE(parse_rate_bps("10mbit", r));
  EXPECT_DOUBLE_EQ(r, 10e6);
  EXPECT_TRUE(parse_rate_bps("500kbit", r));
  EXPECT_DOUBLE_EQ(r, 500e3);
  EXPECT_TRUE(parse_rate_bps("2MBps", r));
  EXPECT_DOUBLE_EQ(r, 16e6);
  EXPECT_TRUE(parse_rate_bps("0", r));
  EXPECT_DOUBLE_EQ(r, 0.0);
  EXPECT_FALSE(parse_rate_bps("fast", r));
  DirectionConfig c;
  c.delay_ns = 5 * kMs;
  c.loss = 0.01;
  EXPECT_NE(describe(c).find("delay=5ms"), std::string::npos);
  EXPECT_NE(describe(c).find("loss=1%"), std::string::npos);
}
