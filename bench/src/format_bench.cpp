// Cost of formatting one trajectory.csv row (sim/record Recorder::record:
// 2 states x 13 doubles + 12 more per vehicle and logged step) with the
// recorder's snprintf("%.9g") versus std::to_chars (C++17 <charconv>), same
// precision and the same text. Evidence for bench/FINDINGS.md (F1).
#include <benchmark/benchmark.h>

#include <charconv>
#include <cstdio>
#include <random>
#include <string>
#include <system_error>
#include <vector>

namespace {

constexpr int kPerRow = 38;  // doubles per trajectory.csv row (after step,t,id)

std::vector<double> values() {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> d(0.0, 2.0);
  std::vector<double> v(kPerRow * 64);
  for (auto& x : v) x = d(rng);
  return v;
}

void append_snprintf(std::string& b, double v) {
  char tmp[32];
  const int n = std::snprintf(tmp, sizeof tmp, "%.9g,", v);
  b.append(tmp, static_cast<std::size_t>(n));
}

void append_to_chars(std::string& b, double v) {
  char tmp[32];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp - 1, v, std::chars_format::general, 9);
  *r.ptr = ',';
  b.append(tmp, static_cast<std::size_t>(r.ptr + 1 - tmp));
}

// Shortest round-trip form (Ryu; exact, up to 17 digits; different text).
void append_to_chars_shortest(std::string& b, double v) {
  char tmp[32];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp - 1, v);
  *r.ptr = ',';
  b.append(tmp, static_cast<std::size_t>(r.ptr + 1 - tmp));
}

void BM_RowSnprintf(benchmark::State& st) {
  const auto v = values();
  std::string b;
  std::size_t off = 0;
  for (auto _ : st) {
    b.clear();
    for (int i = 0; i < kPerRow; ++i) append_snprintf(b, v[off + static_cast<std::size_t>(i)]);
    off = (off + kPerRow) % (v.size() - kPerRow);
    benchmark::DoNotOptimize(b.data());
  }
}
BENCHMARK(BM_RowSnprintf);

void BM_RowToChars(benchmark::State& st) {
  const auto v = values();
  std::string b;
  std::size_t off = 0;
  for (auto _ : st) {
    b.clear();
    for (int i = 0; i < kPerRow; ++i) append_to_chars(b, v[off + static_cast<std::size_t>(i)]);
    off = (off + kPerRow) % (v.size() - kPerRow);
    benchmark::DoNotOptimize(b.data());
  }
}
BENCHMARK(BM_RowToChars);

void BM_RowToCharsShortest(benchmark::State& st) {
  const auto v = values();
  std::string b;
  std::size_t off = 0;
  for (auto _ : st) {
    b.clear();
    for (int i = 0; i < kPerRow; ++i) append_to_chars_shortest(b, v[off + static_cast<std::size_t>(i)]);
    off = (off + kPerRow) % (v.size() - kPerRow);
    benchmark::DoNotOptimize(b.data());
  }
}
BENCHMARK(BM_RowToCharsShortest);

// Same text? (checked once, printed as a counter: 1 = identical for all samples)
void BM_SameText(benchmark::State& st) {
  const auto v = values();
  bool same = true;
  for (auto _ : st) {
    for (double x : v) {
      std::string a, b;
      append_snprintf(a, x);
      append_to_chars(b, x);
      same = same && a == b;
    }
  }
  st.counters["identical"] = same ? 1 : 0;
}
BENCHMARK(BM_SameText)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
