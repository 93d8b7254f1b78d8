#include "kairos/net/netem.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace kairos::net {

// ---- Rng ---------------------------------------------------------------------

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

std::int64_t Rng::symmetric(std::int64_t span) {
  if (span <= 0) {
    (void)next();  // keep the sequence independent of the configuration
    return 0;
  }
  const auto width = static_cast<std::uint64_t>(span) * 2 + 1;
  return static_cast<std::int64_t>(next() % width) - span;
}

// ---- TokenBucket ---------------------------------------------------------------

TokenBucket::TokenBucket(double rate_bytes_per_s, std::int64_t burst_bytes)
    : rate_(rate_bytes_per_s), burst_(std::max<std::int64_t>(1, burst_bytes)) {}

double TokenBucket::tokens_at(std::int64_t t_ns) const {
  if (!started_) return static_cast<double>(burst_);
  const double accrued = static_cast<double>(t_ns - last_ns_) * 1e-9 * rate_;
  return std::min(static_cast<double>(burst_), tokens_ + accrued);
}

std::int64_t TokenBucket::peek(std::int64_t now_ns, std::int64_t bytes) const {
  if (unlimited()) return now_ns;
  const std::int64_t t0 = started_ ? std::max(now_ns, last_ns_) : now_ns;
  const double tokens = tokens_at(t0);
  const double need = static_cast<double>(std::min(bytes, burst_));
  if (tokens >= need) return t0;
  // (tolerance: 1e-3 ns of rounding must not cost a whole nanosecond)
  const double wait_ns = std::ceil((need - tokens) * 1e9 / rate_ - 1e-3);
  return t0 + static_cast<std::int64_t>(wait_ns);
}

std::int64_t TokenBucket::reserve(std::int64_t now_ns, std::int64_t bytes) {
  if (unlimited()) return now_ns;
  const std::int64_t depart = peek(now_ns, bytes);
  // Tokens at the departure (>= need by construction, up to rounding), minus the frame.
  const double tokens = std::max(tokens_at(depart), static_cast<double>(std::min(bytes, burst_)));
  tokens_ = tokens - static_cast<double>(bytes);
  last_ns_ = depart;
  started_ = true;
  return depart;
}

// ---- Impairment ------------------------------------------------------------------

namespace {
TokenBucket make_bucket(const DirectionConfig& c) {
  if (c.rate_bits_per_s <= 0.0) return {};
  const double bytes_per_s = c.rate_bits_per_s / 8.0;
  std::int64_t burst = c.burst_bytes;
  if (burst <= 0) burst = std::max<std::int64_t>(2 * 1514, static_cast<std::int64_t>(bytes_per_s * 1e-3));
  return TokenBucket(bytes_per_s, burst);
}
}  // namespace

Impairment::Impairment(const DirectionConfig& config, std::uint64_t seed)
    : cfg_(config), rng_(seed), bucket_(make_bucket(config)) {}

Admission Impairment::admit(std::int64_t now_ns, std::int64_t bytes, std::size_t queued_frames,
                            std::int64_t queued_bytes) {
  // Two draws per frame whatever the configuration: the loss pattern of a
  // given seed does not depend on the jitter setting and vice versa.
  const double u = rng_.uniform();
  const std::int64_t jitter = rng_.symmetric(cfg_.jitter_ns);
  Admission a;
  if (cfg_.loss > 0.0 && u < cfg_.loss) {
    a.verdict = Verdict::DropLoss;
    return a;
  }
  if (queued_frames >= cfg_.limit_frames || queued_bytes + bytes > cfg_.limit_bytes) {
    a.verdict = Verdict::DropQueue;
    return a;
  }
  std::int64_t depart = now_ns;
  if (!bucket_.unlimited()) {
    const std::int64_t d = bucket_.peek(now_ns, bytes);
    if (d - now_ns > cfg_.max_backlog_ns) {
      a.verdict = Verdict::DropBacklog;
      return a;
    }
    depart = bucket_.reserve(now_ns, bytes);
  }
  std::int64_t release = depart + std::max<std::int64_t>(0, cfg_.delay_ns + jitter);
  if (!cfg_.reorder) release = std::max(release, last_release_ns_);
  last_release_ns_ = release;
  a.verdict = Verdict::Forward;
  a.release_ns = release;
  return a;
}

// ---- parsing -----------------------------------------------------------------------

namespace {
std::string lower(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}
// Splits "12.5ms" into 12.5 and "ms"; false when there is no number.
bool split_number(const std::string& text, double& value, std::string& unit) {
  if (text.empty()) return false;
  const char* begin = text.c_str();
  char* end = nullptr;
  value = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(value)) return false;
  unit = lower(std::string(end));
  unit.erase(0, unit.find_first_not_of(' '));
  return true;
}
}  // namespace

bool parse_duration_ns(const std::string& text, std::int64_t& out_ns) {
  double v = 0;
  std::string unit;
  if (!split_number(text, v, unit) || v < 0) return false;
  double scale = 0;
  if (unit.empty() || unit == "ms") scale = 1e6;
  else if (unit == "s") scale = 1e9;
  else if (unit == "us") scale = 1e3;
  else if (unit == "ns") scale = 1;
  else return false;
  out_ns = static_cast<std::int64_t>(std::llround(v * scale));
  return true;
}

bool parse_probability(const std::string& text, double& out) {
  double v = 0;
  std::string unit;
  if (!split_number(text, v, unit)) return false;
  if (unit == "%") v /= 100.0;
  else if (!unit.empty()) return false;
  if (v < 0.0 || v > 1.0) return false;
  out = v;
  return true;
}

bool parse_rate_bps(const std::string& text, double& out_bits_per_s) {
  double v = 0;
  std::string unit;
  // Units are matched case-sensitively for B (bytes) vs b (bits) before lowering.
  if (text.empty()) return false;
  const char* begin = text.c_str();
  char* end = nullptr;
  v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v) || v < 0) return false;
  std::string raw(end);
  const bool bytes = raw.size() >= 3 && raw.compare(raw.size() - 3, 3, "Bps") == 0;
  unit = lower(raw);
  double scale = 0;
  if (unit.empty() || unit == "bit" || unit == "bps") scale = 1;
  else if (unit == "kbit" || unit == "kbps") scale = 1e3;
  else if (unit == "mbit" || unit == "mbps") scale = 1e6;
  else if (unit == "gbit" || unit == "gbps") scale = 1e9;
  else return false;
  if (bytes) scale *= 8;
  out_bits_per_s = v * scale;
  return true;
}

namespace {
std::string fmt_ns(std::int64_t ns) {
  char buf[64];
  if (ns == 0) return "0";
  if (ns % 1'000'000 == 0) std::snprintf(buf, sizeof buf, "%lldms", static_cast<long long>(ns / 1'000'000));
  else if (ns % 1000 == 0) std::snprintf(buf, sizeof buf, "%lldus", static_cast<long long>(ns / 1000));
  else std::snprintf(buf, sizeof buf, "%lldns", static_cast<long long>(ns));
  return buf;
}
}  // namespace

std::string describe(const DirectionConfig& c) {
  std::ostringstream os;
  os << "delay=" << fmt_ns(c.delay_ns) << " jitter=" << fmt_ns(c.jitter_ns) << " loss=" << c.loss * 100.0 << "%";
  if (c.rate_bits_per_s > 0) os << " rate=" << c.rate_bits_per_s / 1e3 << "kbit";
  else os << " rate=unlimited";
  os << " limit=" << c.limit_frames << (c.reorder ? " reorder" : "");
  return os.str();
}

std::string describe(const DirectionCounters& c) {
  std::ostringstream os;
  os << "received=" << c.received << " forwarded=" << c.forwarded << " dropped=" << c.dropped()
     << " (loss=" << c.dropped_loss << " queue=" << c.dropped_queue << " backlog=" << c.dropped_backlog
     << " tx=" << c.dropped_tx << ") delayed=" << c.delayed << " discarded=" << c.discarded
     << " bytes=" << c.bytes_forwarded << " max_queue=" << c.max_queue_frames;
  return os.str();
}

}  // namespace kairos::net
