#include "ack_pacer.hpp"

namespace kairos::sim_node {

AckPacer::AckPacer(Drain drain) : drain_(std::move(drain)), thread_([this] { loop(); }) {}

AckPacer::~AckPacer() {
  {
    std::lock_guard<std::mutex> l(mu_);
    stop_ = true;
  }
  acked_cv_.notify_all();
  thread_.join();
}

void AckPacer::wrote(std::uint64_t k) {
  std::unique_lock<std::mutex> l(mu_);
  written_ = k;
  if (k % kCheckEvery != 0 || k <= acked_ + kWindow) return;
  const auto t0 = std::chrono::steady_clock::now();
  acked_cv_.wait_for(l, kMaxWait, [&] { return k <= acked_ + kWindow || stop_; });
  ++waits_;
  waited_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void AckPacer::loop() {
  std::unique_lock<std::mutex> l(mu_);
  while (!stop_) {
    const std::uint64_t k = written_;
    if (k <= acked_) {  // nothing new: look again a round later (the loop does not wake us per step)
      acked_cv_.wait_for(l, kRound, [&] { return stop_; });
      continue;
    }
    l.unlock();
    const bool all = drain_(kRound);  // every state up to step k was written before this call
    l.lock();
    if (all && k > acked_) {
      acked_ = k;
      acked_cv_.notify_all();
    }
  }
}

}  // namespace kairos::sim_node
