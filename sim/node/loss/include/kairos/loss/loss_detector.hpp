// Which vehicles the sim has lost, and why: one policy for the lockstep and
// the real-time clock. Pure: no middleware, no clock; the caller passes every
// time in (nanoseconds on one monotonic clock) and applies the verdicts.
//
// The sim sends state k to every live vehicle (request) and each vehicle's
// agent answers with a command for step k (answer). A vehicle owes an answer
// from the moment it has been sent a state newer than its newest answer.
//
// Two ways to lose a vehicle:
// - died: DDS liveliness reports how many agents' Status writers are alive,
//   not which. The vehicles whose writers are expected alive (live, not done)
//   minus the alive count is the number of dead agents still to be named.
//   They are named once a loss was reported at least `grace_ns` ago, and the
//   vehicles that owe an answer for at least `grace_ns` (the silent ones) are
//   no more than that number: while more are silent, live ones are merely slow
//   and the sim waits (a lapsed lease on a starved host that comes back must
//   not cost a live vehicle).
// - hung: owes an answer for at least `step_timeout_ns` (alive, silent).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace kairos::loss {

struct LossPolicy {
  /// How long a liveliness loss and the silence of the vehicles to blame must
  /// last before they are named dead. A live agent's lapsed lease comes back
  /// within it; a dead one is named within lease + grace of its death.
  std::int64_t grace_ns = 300'000'000;
  /// A vehicle owing an answer this long is lost as hung.
  std::int64_t step_timeout_ns = 2'000'000'000;
};

enum class Cause { kDied, kHung };

struct Loss {
  std::size_t vehicle = 0;
  Cause cause = Cause::kDied;
};

class LossDetector {
 public:
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();

  LossDetector(std::size_t vehicles, LossPolicy policy);

  /// State k was sent to every live vehicle at now_ns (sending k again, e.g.
  /// a re-send of a lost sample, is not a new request).
  void request(std::uint64_t k, std::int64_t now_ns);
  /// Vehicle i answered `step` with a valid command received at recv_ns.
  /// Answers older than the vehicle's newest are ignored.
  void answer(std::size_t i, std::uint64_t step, std::int64_t recv_ns);
  /// Liveliness of the agents' Status writers: how many are alive, and when a
  /// loss (a writer not alive, or one alive writer fewer) was last reported
  /// (kNever: none yet).
  void liveliness(int alive_writers, std::int64_t last_loss_ns);
  /// Agent i reported it is done: its Status writer may go away at any time.
  void done(std::size_t i);
  /// Vehicle i leaves the run by the scenario's script (a fault): not live,
  /// owes nothing, and is never reported lost.
  void remove(std::size_t i);

  /// The vehicles lost at now_ns (each returned once, deaths first), marked
  /// not live from here on.
  std::vector<Loss> evaluate(std::int64_t now_ns);

  bool live(std::size_t i) const { return live_[i] != 0; }
  /// Per vehicle: 1 while live (the sim sends it states and awaits it).
  const std::vector<char>& live_flags() const { return live_; }
  /// Live and owing an answer to the newest request.
  bool owes(std::size_t i) const { return live_[i] && owed_since_[i] != kNever; }
  std::size_t size() const { return live_.size(); }

 private:
  LossPolicy policy_;
  std::vector<char> live_;
  std::vector<char> done_;
  std::vector<std::int64_t> newest_;      // newest answered step, -1: none
  std::vector<std::int64_t> owed_since_;  // kNever: owes nothing
  std::int64_t last_request_ = -1;
  int alive_writers_ = 0;
  std::int64_t last_loss_ns_ = kNever;
};

}  // namespace kairos::loss
