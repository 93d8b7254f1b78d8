// Lockstep pacing to a reader of the state topics besides the agents (a
// recorder), kept off the step loop's critical path.
//
// The state writers keep the last dds::kRepairDepth samples: a reader whose
// socket dropped samples while it was starved of CPU gets them repaired only
// while they are in that history. So the sim must not run more than that far
// ahead of its slowest reader, but waiting for acknowledgements in the loop
// costs up to a heartbeat period each time even when every reader keeps up.
// Here a thread of its own waits for them (`drain`: true once every sample
// written before the call is acknowledged by every matched reader, within
// the timeout) and keeps the newest step known acknowledged. The loop calls
// wrote(k) once state k is out; every kCheckEvery steps, if step k is more
// than kWindow steps ahead of the acknowledged one, it waits (at most
// kMaxWait) until it is not. A reader that keeps up costs the loop nothing;
// a slower one paces it with at most kWindow + kCheckEvery states
// unacknowledged, which leaves an eighth of the history for re-sent states
// (lockstep re-sends an unanswered state every 100 ms). The window is wide
// because acknowledgements come with heartbeats, about every 100 ms: a
// reader that keeps up is up to 100 ms of steps behind in them.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

#include "kairos/dds/dds.hpp"

namespace kairos::sim_node {

class AckPacer {
 public:
  using Drain = std::function<bool(std::chrono::milliseconds)>;
  static constexpr std::uint64_t kCheckEvery = dds::kRepairDepth / 8;
  static constexpr std::uint64_t kWindow = 3 * dds::kRepairDepth / 4;
  // Below the agents' silence the sim's loss rule tolerates (sim_node.cpp
  // kDeathGraceNs): the agents are silent while the sim waits.
  static constexpr std::chrono::milliseconds kMaxWait{100};
  // The thread's longest single wait, so the destructor returns soon.
  static constexpr std::chrono::milliseconds kRound{10};

  /// Starts the thread; no state counts as acknowledged until `drain` says so.
  explicit AckPacer(Drain drain);
  ~AckPacer();  ///< stops and joins the thread (at most about kRound)
  AckPacer(const AckPacer&) = delete;
  AckPacer& operator=(const AckPacer&) = delete;

  /// State k has been written to every vehicle (the loop's thread only).
  void wrote(std::uint64_t k);
  /// How often wrote() waited, and how long in all [s].
  std::uint64_t waits() const { return waits_; }
  double waited_s() const { return waited_s_; }

 private:
  void loop();

  Drain drain_;
  std::mutex mu_;
  std::condition_variable acked_cv_;
  std::uint64_t written_ = 0;  // guarded by mu_
  std::uint64_t acked_ = 0;    // guarded by mu_: every state up to this step is acknowledged
  bool stop_ = false;          // guarded by mu_
  std::uint64_t waits_ = 0;
  double waited_s_ = 0.0;
  std::thread thread_;
};

}  // namespace kairos::sim_node
