// Shared bits of the raw (vendor-API) ping-pong programs: CLI, clock, result
// file. Deliberately independent of kairos/dds: the raw baseline must not go
// through the code it is the baseline for.
//
//   kairos-bench-raw-<vendor> --role ping|pong --domain D --samples N [--warmup W]
//                             [--out FILE] [--timeout-s T] [--vehicles N] [--id I]
// Topics bench/raw/<i>/state and bench/raw/<i>/command per vehicle i (as kairos).
// ping (the sim's side): writes VehicleState k (stamp_ns = CLOCK_MONOTONIC),
//   takes the answering Command in a listener, records recv - state_stamp_ns,
//   wakes the main thread (condition variable) which writes state k+1, exactly
//   the kairos-sim lockstep layout. A state unanswered for 100 ms is re-sent.
// pong (the agent's side): echoes every VehicleState of vehicle --id as a Command
//   from a listener. With --vehicles N the ping is the bare lockstep prototype
//   of kairos-sim (N pong processes, one per vehicle); it also writes OUT.json
//   with its real-time factor at dt = 1 ms.
// Exit codes: 0 ok, 2 middleware error / timeout, 3 usage.
#pragma once

#include <time.h>

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace kairos_bench_raw {

inline std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Args {
  std::string role;
  int domain = 0;
  long samples = 1000;
  long warmup = 100;
  std::string out;
  double timeout_s = 60.0;
  int vehicles = 1;  // ping: vehicles served in lockstep; pong: ignored
  int id = 0;        // pong: the vehicle it answers for
  long period_us = 0;  // ping: 0 = lockstep; else real time, one step per period (as kairos-sim --mode realtime)
};

inline int parse_args(int argc, char** argv, Args& a, const char* prog) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto val = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s: %s needs a value\n", prog, k.c_str());
        std::exit(3);
      }
      return argv[++i];
    };
    if (k == "--role") a.role = val();
    else if (k == "--domain") a.domain = std::atoi(val());
    else if (k == "--samples") a.samples = std::atol(val());
    else if (k == "--warmup") a.warmup = std::atol(val());
    else if (k == "--out") a.out = val();
    else if (k == "--timeout-s") a.timeout_s = std::atof(val());
    else if (k == "--vehicles") a.vehicles = std::atoi(val());
    else if (k == "--id") a.id = std::atoi(val());
    else if (k == "--period-us") a.period_us = std::atol(val());
    else if (k == "--help" || k == "-h") {
      std::printf("%s --role ping|pong --domain D --samples N [--warmup W] [--out FILE] [--timeout-s T] [--vehicles N (ping)] [--period-us P (ping: real time)] [--id I (pong)]\n", prog);
      std::exit(0);
    } else {
      std::fprintf(stderr, "%s: unknown argument '%s' (see --help)\n", prog, k.c_str());
      return 3;
    }
  }
  if (a.role != "ping" && a.role != "pong") {
    std::fprintf(stderr, "%s: --role ping|pong is required\n", prog);
    return 3;
  }
  if (a.domain < 0 || a.domain > 232 || a.samples < 1 || a.warmup < 0 || a.vehicles < 1 || a.id < 0 || a.period_us < 0) {
    std::fprintf(stderr, "%s: bad --domain/--samples/--warmup/--vehicles/--id/--period-us\n", prog);
    return 3;
  }
  return -1;
}

// The ping side's bookkeeping: filled by the command listeners, read by main.
// One slot per vehicle; rtt_ns[step * n + vehicle].
struct PingState {
  std::mutex mu;
  std::condition_variable cv;
  std::size_t n = 1;
  std::uint64_t cur = 0;              // step the main loop waits for
  std::size_t remaining = 0;          // vehicles still to answer `cur`
  std::vector<std::uint64_t> answered;  // per vehicle: newest answered step (+1; 0 = none)
  std::vector<std::int64_t> rtt_ns;

  void on_command(std::size_t vehicle, std::uint64_t step, std::int64_t state_stamp_ns, std::int64_t recv_ns) {
    bool wake = false;
    {
      std::lock_guard<std::mutex> l(mu);
      if (vehicle >= n || step != cur || answered[vehicle] == step + 1) return;
      answered[vehicle] = step + 1;
      const std::size_t idx = static_cast<std::size_t>(step) * n + vehicle;
      if (idx < rtt_ns.size()) rtt_ns[idx] = recv_ns - state_stamp_ns;
      wake = --remaining == 0;
    }
    if (wake) cv.notify_all();
  }
};

// Polls (2 ms) until every vehicle's state writer and command reader are
// matched; false, with a message, once now_ns() passes deadline_ns.
template <class MatchedFn>
bool wait_all_matched(std::size_t n, std::int64_t deadline_ns, const Args& a, MatchedFn matched, const char* prog) {
  for (std::size_t i = 0; i < n; ++i) {
    while (!matched(i)) {
      if (now_ns() > deadline_ns) {
        std::fprintf(stderr, "%s: ping: vehicle %zu not matched within %.0f s\n", prog, i, a.timeout_s);
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  return true;
}

// The real-time loop of the ping side (--period-us P, the bare prototype of
// kairos-sim --mode realtime): state k of every vehicle is written at
// t0 + k P whether or not the answers have come; at the next tick an answer to
// k that has not arrived counts as late, as kairos-sim counts a command older
// than the step it is applied to. Returns the late fraction after the warm-up.
template <class WriteFn>
double realtime_rounds(const Args& a, std::size_t n, PingState& st, WriteFn& write) {
  const std::uint64_t total = static_cast<std::uint64_t>(a.samples + a.warmup);
  std::uint64_t late = 0, counted = 0;
  const std::int64_t t0 = now_ns();
  for (std::uint64_t k = 0; k <= total; ++k) {
    const std::int64_t tick = t0 + static_cast<std::int64_t>(k) * a.period_us * 1000;
    timespec ts{static_cast<time_t>(tick / 1'000'000'000), static_cast<long>(tick % 1'000'000'000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    {
      std::lock_guard<std::mutex> l(st.mu);
      if (k > static_cast<std::uint64_t>(a.warmup)) {
        for (std::size_t i = 0; i < n; ++i) late += st.answered[i] != k;  // no answer to k-1 yet
        counted += n;
      }
      st.cur = k;
      st.remaining = n;
    }
    if (k < total)
      for (std::size_t i = 0; i < n; ++i) write(k, i);
  }
  return counted ? static_cast<double>(late) / static_cast<double>(counted) : 0.0;
}

// The lockstep loop of the ping side (the bare prototype of kairos-sim's):
// write state k of every vehicle, wait for every answer to k, next k.
// t_start is set when the warm-up ends. Returns 0, or 2 on timeout.
template <class WriteFn>
int lockstep_rounds(const Args& a, std::size_t n, PingState& st, WriteFn& write, const char* prog, std::int64_t& t_start) {
  const std::uint64_t total = static_cast<std::uint64_t>(a.samples + a.warmup);
  const std::int64_t deadline = now_ns() + static_cast<std::int64_t>(a.timeout_s * 1e9);
  for (std::uint64_t k = 0; k < total; ++k) {
    if (k == static_cast<std::uint64_t>(a.warmup)) t_start = now_ns();
    {
      std::lock_guard<std::mutex> l(st.mu);
      st.cur = k;
      st.remaining = n;
    }
    for (std::size_t i = 0; i < n; ++i) write(k, i);
    std::int64_t resend = now_ns() + 100'000'000;
    std::unique_lock<std::mutex> l(st.mu);
    while (st.remaining > 0) {
      const std::int64_t now = now_ns();
      if (now > deadline) {
        std::fprintf(stderr, "%s: timeout at step %llu (%zu of %zu vehicles silent)\n", prog,
                     static_cast<unsigned long long>(k), st.remaining, n);
        return 2;
      }
      if (now >= resend) {  // lost sample / answer written before the match: re-send
        std::vector<std::size_t> missing;
        for (std::size_t i = 0; i < n; ++i)
          if (st.answered[i] != k + 1) missing.push_back(i);
        l.unlock();
        for (std::size_t i : missing) write(k, i);
        l.lock();
        resend = now_ns() + 100'000'000;
        continue;
      }
      st.cv.wait_for(l, std::chrono::nanoseconds(resend - now));
    }
  }
  return 0;
}

// The ping side, lockstep (--period-us 0) or real time. `write(step, vehicle)`
// writes VehicleState `step` of `vehicle`. Writes a.out (CSV
// step,vehicle,rtt_ns without the warm-up) and a.out.json.
template <class WriteFn>
int ping_loop(const Args& a, std::size_t n, double matched_s, PingState& st, WriteFn write, const char* prog) {
  const std::uint64_t total = static_cast<std::uint64_t>(a.samples + a.warmup);
  {
    std::lock_guard<std::mutex> l(st.mu);
    st.n = n;
    st.answered.assign(n, 0);
    st.rtt_ns.assign(static_cast<std::size_t>(total) * n, 0);
  }
  std::int64_t t_start = now_ns();
  double late_fraction = -1.0;  // real time only
  if (a.period_us > 0) {
    late_fraction = realtime_rounds(a, n, st, write);
  } else if (const int rc = lockstep_rounds(a, n, st, write, prog, t_start); rc != 0) {
    return rc;
  }
  const double wall_s = static_cast<double>(now_ns() - t_start) * 1e-9;
  FILE* f = a.out.empty() ? stdout : std::fopen(a.out.c_str(), "w");
  if (!f) {
    std::fprintf(stderr, "%s: cannot write %s\n", prog, a.out.c_str());
    return 2;
  }
  std::fprintf(f, "step,vehicle,rtt_ns\n");
  for (std::uint64_t k = static_cast<std::uint64_t>(a.warmup); k < total; ++k)
    for (std::size_t i = 0; i < n; ++i)
      std::fprintf(f, "%llu,%zu,%lld\n", static_cast<unsigned long long>(k), i,
                   static_cast<long long>(st.rtt_ns[static_cast<std::size_t>(k) * n + i]));
  if (f != stdout) std::fclose(f);
  if (!a.out.empty()) {
    FILE* j = std::fopen((a.out + ".json").c_str(), "w");
    if (j) {
      // Sim seconds per wall second at dt = 1 ms (the bare lockstep real-time factor).
      std::fprintf(j, "{\"vehicles\": %zu, \"steps\": %ld, \"wall_s\": %.6f, \"realtime_factor\": %.6f, \"matched_s\": %.6f",
                   n, a.samples, wall_s, wall_s > 0 ? static_cast<double>(a.samples) * 1e-3 / wall_s : 0.0, matched_s);
      if (late_fraction >= 0) std::fprintf(j, ", \"period_us\": %ld, \"late_fraction\": %.6f", a.period_us, late_fraction);
      std::fprintf(j, "}\n");
      std::fclose(j);
    }
  }
  return 0;
}

}  // namespace kairos_bench_raw
