#include "kairos/loss/loss_detector.hpp"

namespace kairos::loss {

LossDetector::LossDetector(std::size_t vehicles, LossPolicy policy)
    : policy_(policy),
      live_(vehicles, 1),
      done_(vehicles, 0),
      newest_(vehicles, -1),
      owed_since_(vehicles, kNever) {}

void LossDetector::request(std::uint64_t k, std::int64_t now_ns) {
  const auto step = static_cast<std::int64_t>(k);
  if (step <= last_request_) return;
  last_request_ = step;
  for (std::size_t i = 0; i < live_.size(); ++i)
    if (live_[i] && newest_[i] < step && owed_since_[i] == kNever) owed_since_[i] = now_ns;
}

void LossDetector::answer(std::size_t i, std::uint64_t step, std::int64_t recv_ns) {
  const auto s = static_cast<std::int64_t>(step);
  if (s <= newest_[i]) return;
  newest_[i] = s;
  // Still behind the newest request (real time): it owes the next one from now.
  owed_since_[i] = s >= last_request_ ? kNever : recv_ns;
}

void LossDetector::liveliness(int alive_writers, std::int64_t last_loss_ns) {
  alive_writers_ = alive_writers;
  last_loss_ns_ = last_loss_ns;
}

void LossDetector::done(std::size_t i) { done_[i] = 1; }

void LossDetector::remove(std::size_t i) {
  live_[i] = 0;
  done_[i] = 1;
  owed_since_[i] = kNever;
}

std::vector<Loss> LossDetector::evaluate(std::int64_t now_ns) {
  std::vector<Loss> out;
  int expected = 0;
  std::vector<std::size_t> silent;
  for (std::size_t i = 0; i < live_.size(); ++i) {
    if (!live_[i]) continue;
    if (!done_[i]) ++expected;
    if (owed_since_[i] != kNever && now_ns - owed_since_[i] >= policy_.grace_ns) silent.push_back(i);
  }
  const int unnamed = expected - alive_writers_;
  if (unnamed > 0 && last_loss_ns_ != kNever && now_ns - last_loss_ns_ >= policy_.grace_ns && !silent.empty() &&
      silent.size() <= static_cast<std::size_t>(unnamed)) {
    for (std::size_t i : silent) {
      live_[i] = 0;
      out.push_back({i, Cause::kDied});
    }
  }
  for (std::size_t i = 0; i < live_.size(); ++i) {
    if (live_[i] && owed_since_[i] != kNever && now_ns - owed_since_[i] >= policy_.step_timeout_ns) {
      live_[i] = 0;
      out.push_back({i, Cause::kHung});
    }
  }
  return out;
}

}  // namespace kairos::loss
