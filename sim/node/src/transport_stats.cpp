#include "transport_stats.hpp"

#include <algorithm>
#include <cstdio>

namespace kairos::sim_node {

namespace {
// The bin where the cumulative count first reaches q of the total (0 when empty).
double percentile(const std::vector<std::uint64_t>& hist, double q) {
  std::uint64_t total = 0;
  for (auto c : hist) total += c;
  if (total == 0) return 0.0;
  const double want = q * static_cast<double>(total);
  std::uint64_t acc = 0;
  for (std::size_t i = 0; i < hist.size(); ++i) {
    acc += hist[i];
    if (static_cast<double>(acc) >= want) return static_cast<double>(i);
  }
  return static_cast<double>(hist.size() - 1);
}
double hist_max(const std::vector<std::uint64_t>& hist) {
  for (std::size_t i = hist.size(); i-- > 0;)
    if (hist[i]) return static_cast<double>(i);
  return 0.0;
}
record::CommandAge age_of(const std::vector<std::uint64_t>& hist) {
  return {percentile(hist, 0.50), percentile(hist, 0.99), hist_max(hist)};
}
}  // namespace

TransportStats::TransportStats(std::size_t vehicles, bool keep_samples, std::size_t expected_samples)
    : age_hist_(vehicles, std::vector<std::uint64_t>(kAgeBins, 0)), rtt_hist_us_(kRttBinsUs, 0), keep_samples_(keep_samples) {
  if (keep_samples_) samples_.reserve(expected_samples);
}

void TransportStats::round_trip(std::uint64_t step, std::size_t i, std::int64_t rtt_ns) {
  const std::int64_t rtt_us = rtt_ns / 1000;
  ++rtt_hist_us_[static_cast<std::size_t>(std::clamp<std::int64_t>(rtt_us, 0, kRttBinsUs - 1))];
  if (keep_samples_) samples_.push_back({step, static_cast<std::uint32_t>(i), rtt_ns});
}

void TransportStats::command_age(std::size_t i, std::uint64_t age) {
  ++age_hist_[i][std::min<std::uint64_t>(age, kAgeBins - 1)];
}

double TransportStats::rtt_percentile_us(double q) const { return percentile(rtt_hist_us_, q); }

record::TransportMetrics TransportStats::summary(double time_to_start_s, bool realtime, double rate) const {
  record::TransportMetrics t;
  t.time_to_start_s = time_to_start_s;
  t.command_rtt_p50_us = percentile(rtt_hist_us_, 0.50);
  t.command_rtt_p99_us = percentile(rtt_hist_us_, 0.99);
  t.command_rtt_max_us = hist_max(rtt_hist_us_);
  if (!realtime) return t;
  record::TransportMetrics::Realtime r;
  r.rate = rate;
  r.overruns = overruns_;
  r.slip_s = static_cast<double>(slip_ns_) * 1e-9;
  std::vector<std::uint64_t> all(kAgeBins, 0);
  for (const auto& h : age_hist_) {
    for (std::size_t b = 0; b < kAgeBins; ++b) all[b] += h[b];
    r.vehicle_age.push_back(age_of(h));
  }
  r.age = age_of(all);
  for (std::size_t b = 0; b < kAgeBins; ++b)
    if (all[b]) r.age_histogram[b] = all[b];
  t.realtime = r;
  return t;
}

bool TransportStats::write_latency_csv(const std::string& path) const {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "step,vehicle,rtt_ns\n");
  for (const Sample& s : samples_)
    std::fprintf(f, "%llu,%u,%lld\n", static_cast<unsigned long long>(s.step), s.vehicle, static_cast<long long>(s.rtt_ns));
  return std::fclose(f) == 0;
}

}  // namespace kairos::sim_node
