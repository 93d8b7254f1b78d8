// kairos-netem's impairment model, pure (no sockets, no clocks, no threads):
// a frame offered at time `now` is either dropped (random loss, full queue,
// shaper backlog too long) or scheduled for release at a computed time.
//
//   per direction:  loss (seeded PRNG)  ->  token bucket (rate, burst)  ->  delay + jitter  ->  release
//
// All times are integer nanoseconds on the caller's clock (the relay uses
// CLOCK_MONOTONIC). Everything is deterministic for a given seed and input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "kairos/core/random.hpp"

namespace kairos::net {

// Seeded random numbers for loss and jitter (core::Xoshiro256: the same
// sequence on every platform and standard library).
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : gen_(seed) {}
  std::uint64_t next() { return gen_.next(); }
  // Uniform in [0, 1) with 53 random bits.
  double uniform();
  // Uniform integer in [-span, +span] (span >= 0).
  std::int64_t symmetric(std::int64_t span);

 private:
  core::Xoshiro256 gen_;
};

// Token bucket shaper, FIFO: reserve() returns the earliest time >= now at
// which a frame of `bytes` may leave, given every earlier reservation.
// Tokens (bytes) accrue at `rate_bytes_per_s` up to `burst_bytes`; a frame
// larger than the burst is let through once the bucket is full.
class TokenBucket {
 public:
  TokenBucket() = default;  // unlimited
  TokenBucket(double rate_bytes_per_s, std::int64_t burst_bytes);
  bool unlimited() const { return rate_ <= 0.0; }
  // Departure time of the frame; updates the bucket.
  std::int64_t reserve(std::int64_t now_ns, std::int64_t bytes);
  // Departure time a frame of `bytes` would get, without reserving.
  std::int64_t peek(std::int64_t now_ns, std::int64_t bytes) const;
  double rate_bytes_per_s() const { return rate_; }
  std::int64_t burst_bytes() const { return burst_; }

 private:
  double tokens_at(std::int64_t t_ns) const;
  double rate_ = 0.0;           // bytes per second; <= 0: unlimited
  std::int64_t burst_ = 0;      // bucket depth [bytes]
  double tokens_ = 0.0;         // tokens at last_ns_
  std::int64_t last_ns_ = 0;    // time of the last departure (tokens_ valid there)
  bool started_ = false;
};

// One direction's impairment.
struct DirectionConfig {
  std::int64_t delay_ns = 0;        // one-way delay added to every frame
  std::int64_t jitter_ns = 0;       // uniform in [-jitter, +jitter], result clamped at >= 0
  double loss = 0.0;                // drop probability per frame, 0..1
  double rate_bits_per_s = 0.0;     // token bucket rate; 0 = unlimited
  std::int64_t burst_bytes = 0;     // token bucket depth; 0 = max(2 * 1514, rate * 1 ms)
  std::size_t limit_frames = 10000; // frames held at once (delay queue); beyond: drop
  std::int64_t limit_bytes = 64 << 20;  // bytes held at once; beyond: drop
  std::int64_t max_backlog_ns = 1'000'000'000;  // shaper wait beyond which a frame is dropped
  bool reorder = false;             // jitter may reorder frames (else FIFO: release >= previous)
};

// Parses "5ms", "200us", "1.5s", "0" (bare number: milliseconds) into ns; false on error.
bool parse_duration_ns(const std::string& text, std::int64_t& out_ns);
// Parses "1%", "0.01" (fraction), "0.5%" into a probability 0..1; false on error.
bool parse_probability(const std::string& text, double& out);
// Parses "10mbit", "500kbit", "1gbit", "64000" (bits/s), "2MBps" (bytes/s) into bits/s.
bool parse_rate_bps(const std::string& text, double& out_bits_per_s);
// One-line summary, e.g. "delay=5ms jitter=0 loss=1% rate=unlimited".
std::string describe(const DirectionConfig& c);

enum class Verdict { Forward, DropLoss, DropQueue, DropBacklog };

struct Admission {
  Verdict verdict = Verdict::Forward;
  std::int64_t release_ns = 0;  // when Forward
};

struct DirectionCounters {
  std::uint64_t received = 0;       // frames offered
  std::uint64_t forwarded = 0;      // frames released (popped)
  std::uint64_t delayed = 0;        // released frames that were held > 0 ns
  std::uint64_t dropped_loss = 0;   // random loss
  std::uint64_t dropped_queue = 0;  // queue full (frames or bytes)
  std::uint64_t dropped_backlog = 0;  // shaper backlog over max_backlog_ns
  std::uint64_t dropped_tx = 0;     // reported by the caller (send failed)
  std::uint64_t discarded = 0;      // still queued at shutdown
  std::uint64_t bytes_forwarded = 0;
  std::size_t max_queue_frames = 0;
  std::uint64_t dropped() const { return dropped_loss + dropped_queue + dropped_backlog + dropped_tx; }
};

// The impairment decision for one direction: loss, shaping and delay.
class Impairment {
 public:
  explicit Impairment(const DirectionConfig& config = {}, std::uint64_t seed = 1);
  // Decides the fate of a frame of `bytes` offered at now_ns while the delay
  // queue holds `queued_frames` frames / `queued_bytes` bytes.
  Admission admit(std::int64_t now_ns, std::int64_t bytes, std::size_t queued_frames, std::int64_t queued_bytes);
  const DirectionConfig& config() const { return cfg_; }

 private:
  DirectionConfig cfg_;
  Rng rng_;
  TokenBucket bucket_;
  std::int64_t last_release_ns_ = std::numeric_limits<std::int64_t>::min();
};

// Min-heap of items by release time; equal times leave in insertion order.
template <class T>
class DelayQueue {
 public:
  void push(std::int64_t release_ns, T item, std::int64_t bytes = 0) {
    heap_.push(Entry{release_ns, seq_++, bytes, std::move(item)});
    bytes_ += bytes;
  }
  bool empty() const { return heap_.empty(); }
  std::size_t size() const { return heap_.size(); }
  std::int64_t bytes() const { return bytes_; }
  // Release time of the head; only when !empty().
  std::int64_t next_release_ns() const { return heap_.top().release_ns; }
  bool due(std::int64_t now_ns) const { return !heap_.empty() && heap_.top().release_ns <= now_ns; }
  // Removes and returns the head; only when !empty().
  T pop() {
    Entry e = std::move(const_cast<Entry&>(heap_.top()));
    heap_.pop();
    bytes_ -= e.bytes;
    return std::move(e.item);
  }
  void clear() {
    heap_ = {};
    bytes_ = 0;
  }

 private:
  struct Entry {
    std::int64_t release_ns;
    std::uint64_t seq;
    std::int64_t bytes;
    T item;
  };
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const {
      return a.release_ns != b.release_ns ? a.release_ns > b.release_ns : a.seq > b.seq;
    }
  };
  std::priority_queue<Entry, std::vector<Entry>, Later> heap_;
  std::uint64_t seq_ = 0;
  std::int64_t bytes_ = 0;
};

// One direction of the relay: impairment + delay queue + counters.
// offer() at arrival; pop_due() releases the frames whose time has come.
template <class T>
class Link {
 public:
  explicit Link(const DirectionConfig& config = {}, std::uint64_t seed = 1) : imp_(config, seed) {}

  Verdict offer(std::int64_t now_ns, std::int64_t bytes, T item) {
    ++c_.received;
    const Admission a = imp_.admit(now_ns, bytes, q_.size(), q_.bytes());
    switch (a.verdict) {
      case Verdict::DropLoss: ++c_.dropped_loss; return a.verdict;
      case Verdict::DropQueue: ++c_.dropped_queue; return a.verdict;
      case Verdict::DropBacklog: ++c_.dropped_backlog; return a.verdict;
      case Verdict::Forward: break;
    }
    q_.push(a.release_ns, Held{now_ns, bytes, std::move(item)}, bytes);
    if (q_.size() > c_.max_queue_frames) c_.max_queue_frames = q_.size();
    return a.verdict;
  }
  bool due(std::int64_t now_ns) const { return q_.due(now_ns); }
  bool empty() const { return q_.empty(); }
  std::size_t queued() const { return q_.size(); }
  std::int64_t next_release_ns() const { return q_.next_release_ns(); }
  // Pops the head (caller checked due()); counts it forwarded.
  T pop(std::int64_t now_ns) {
    Held h = q_.pop();
    ++c_.forwarded;
    c_.bytes_forwarded += static_cast<std::uint64_t>(h.bytes);
    if (now_ns > h.arrival_ns) ++c_.delayed;
    return std::move(h.item);
  }
  void count_tx_drop() {
    // The frame was counted forwarded by pop(); it did not leave after all.
    if (c_.forwarded > 0) --c_.forwarded;
    ++c_.dropped_tx;
  }
  // Drops what is left (shutdown).
  void discard_all() {
    c_.discarded += q_.size();
    q_.clear();
  }
  const DirectionCounters& counters() const { return c_; }
  const DirectionConfig& config() const { return imp_.config(); }

 private:
  struct Held {
    std::int64_t arrival_ns;
    std::int64_t bytes;
    T item;
  };
  Impairment imp_;
  DelayQueue<Held> q_;
  DirectionCounters c_;
};

// "forwarded=.. dropped=.. (loss=.. queue=.. backlog=.. tx=..) delayed=.. discarded=.. max_queue=.."
std::string describe(const DirectionCounters& c);

}  // namespace kairos::net
