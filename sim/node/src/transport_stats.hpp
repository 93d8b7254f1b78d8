// The sim's transport figures as the run goes: command round trips, real-time
// command ages and clock overruns. Summarised into record::TransportMetrics
// (metrics.json) at the end; the per-sample round trips optionally as CSV.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kairos/record/recorder.hpp"

namespace kairos::sim_node {

class TransportStats {
 public:
  static constexpr std::size_t kAgeBins = 64;       // command age [steps] 0..62, 63 = ">= 63"
  static constexpr std::size_t kRttBinsUs = 20000;  // 1 us bins up to 20 ms, last = overflow

  /// keep_samples: also keep every round trip for write_latency_csv.
  TransportStats(std::size_t vehicles, bool keep_samples, std::size_t expected_samples);

  /// Vehicle i's command for `step` arrived rtt_ns after its state was written.
  void round_trip(std::uint64_t step, std::size_t i, std::int64_t rtt_ns);
  /// Real time: vehicle i's held command was `age` steps old when integrated.
  void command_age(std::size_t i, std::uint64_t age);
  /// Real time: a tick started more than one period late.
  void overrun() { ++overruns_; }
  /// Real time: the wall-clock origin moved by slip_ns (CPU starvation).
  void slip(std::int64_t slip_ns) { slip_ns_ += slip_ns; }

  double rtt_percentile_us(double q) const;
  /// realtime: with the command age and clock figures (rate = sim s per wall s).
  record::TransportMetrics summary(double time_to_start_s, bool realtime, double rate) const;
  /// CSV step,vehicle,rtt_ns of every kept round trip; false when the file cannot be written.
  bool write_latency_csv(const std::string& path) const;

 private:
  struct Sample {
    std::uint64_t step;
    std::uint32_t vehicle;
    std::int64_t rtt_ns;
  };
  std::vector<std::vector<std::uint64_t>> age_hist_;  // per vehicle
  std::vector<std::uint64_t> rtt_hist_us_;
  bool keep_samples_;
  std::vector<Sample> samples_;
  std::uint64_t overruns_ = 0;
  std::int64_t slip_ns_ = 0;
};

}  // namespace kairos::sim_node
