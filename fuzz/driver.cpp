// The fuzz driver of the default (gcc) build: stands in for libFuzzer so that
// every fuzz target runs in the normal build and in `ctest -L fuzz`.
//
//   fuzz_<target> [-runs=N] [-seed=S] [-max_len=L] [-timeout=T] [-dict=FILE] DIR|FILE...
//
// Runs every corpus input (files, and the files of each directory, in name
// order), then N deterministic mutations of them (seeded by S: the same
// command line feeds the target the same inputs). The flags are spelled as
// libFuzzer's, so one ctest command line drives either. An input that
// crashes, aborts or runs longer than T seconds is saved as crash-<target>
// (timeout-<target>) in the working directory, its name printed, and the
// signal re-raised. Nothing is written to the corpus.
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Input = std::vector<std::uint8_t>;

// The input being run, for the crash handler (async-signal-safe writes only).
const std::uint8_t* g_data = nullptr;
std::size_t g_size = 0;
char g_crash_name[256] = "crash";
char g_timeout_name[256] = "timeout";

void write_all(int fd, const void* p, std::size_t n) {
  const char* c = static_cast<const char*>(p);
  while (n > 0) {
    const ssize_t w = write(fd, c, n);
    if (w <= 0) return;
    c += w;
    n -= static_cast<std::size_t>(w);
  }
}

extern "C" void on_fatal(int sig) {
  const char* name = sig == SIGALRM ? g_timeout_name : g_crash_name;
  const int fd = open(name, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    write_all(fd, g_data, g_size);
    close(fd);
  }
  const char* what = sig == SIGALRM ? "fuzz driver: input timed out; saved as " : "fuzz driver: input crashed; saved as ";
  write_all(2, what, std::strlen(what));
  write_all(2, name, std::strlen(name));
  write_all(2, "\n", 1);
  signal(sig == SIGALRM ? SIGABRT : sig, SIG_DFL);
  raise(sig == SIGALRM ? SIGABRT : sig);
}

// splitmix64: small, seeded, the same sequence on every platform.
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
};

bool read_file(const std::string& path, Input& out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  out.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return true;
}

// libFuzzer dictionary format: one "token" per line (name= prefix and # comments allowed, \\ \" \xNN escapes).
std::vector<Input> read_dict(const std::string& path) {
  std::vector<Input> out;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line)) {
    const auto q0 = line.find('"');
    const auto q1 = line.rfind('"');
    if (line.empty() || line[0] == '#' || q0 == std::string::npos || q1 <= q0) continue;
    Input tok;
    for (std::size_t i = q0 + 1; i < q1; ++i) {
      if (line[i] == '\\' && i + 1 < q1) {
        if (line[i + 1] == 'x' && i + 3 < q1) {
          tok.push_back(static_cast<std::uint8_t>(std::strtoul(line.substr(i + 2, 2).c_str(), nullptr, 16)));
          i += 3;
        } else {
          tok.push_back(static_cast<std::uint8_t>(line[++i]));
        }
      } else {
        tok.push_back(static_cast<std::uint8_t>(line[i]));
      }
    }
    if (!tok.empty()) out.push_back(tok);
  }
  return out;
}

template <class T>
Input bytes_of(T v) {
  Input b(sizeof v);
  std::memcpy(b.data(), &v, sizeof v);
  return b;
}

// Byte patterns that break parsers and arithmetic: boundary integers of every
// width and the special doubles (non-finite, huge, tiny, signed zero).
std::vector<Input> interesting_values() {
  std::vector<Input> v;
  for (unsigned b : {0x00u, 0x01u, 0x04u, 0x05u, 0x1fu, 0x20u, 0x21u, 0x7fu, 0x80u, 0xffu}) v.push_back({static_cast<std::uint8_t>(b)});
  for (std::uint32_t u : {0u, 1u, 4u, 5u, 32u, 33u, 64u, 0x7fffffffu, 0x80000000u, 0xffffffffu}) v.push_back(bytes_of(u));
  for (std::uint64_t u : {0ull, 0x7fffffffffffffffull, 0x8000000000000000ull, ~0ull}) v.push_back(bytes_of(u));
  const double inf = std::numeric_limits<double>::infinity();
  for (double d : {0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, 4.9e-324, 1e300, 1.7976931348623157e308, -1.7976931348623157e308,
                   inf, -inf, inf - inf, 1e9, -1e9, 3.141592653589793, 6.283185307179586})
    v.push_back(bytes_of(d));
  return v;
}

class Mutator {
 public:
  Mutator(std::uint64_t seed, std::size_t max_len, std::vector<Input> dict)
      : rng_{seed}, max_len_(max_len), dict_(std::move(dict)), values_(interesting_values()) {}

  Input mutate(const std::vector<Input>& corpus) {
    Input x = corpus.empty() ? Input{} : corpus[rng_.below(corpus.size())];
    const std::size_t rounds = 1 + rng_.below(4);
    for (std::size_t r = 0; r < rounds; ++r) once(x, corpus);
    if (x.size() > max_len_) x.resize(max_len_);
    return x;
  }

 private:
  void insert(Input& x, const Input& what) {
    const std::size_t at = rng_.below(x.size() + 1);
    x.insert(x.begin() + static_cast<std::ptrdiff_t>(at), what.begin(), what.end());
  }
  void overwrite(Input& x, const Input& what) {
    if (x.size() < what.size()) return insert(x, what);
    const std::size_t at = rng_.below(x.size() - what.size() + 1);
    std::copy(what.begin(), what.end(), x.begin() + static_cast<std::ptrdiff_t>(at));
  }
  void once(Input& x, const std::vector<Input>& corpus) {
    switch (rng_.below(10)) {
      case 0:  // flip one bit
        if (!x.empty()) x[rng_.below(x.size())] ^= static_cast<std::uint8_t>(1u << rng_.below(8));
        break;
      case 1:  // random byte
        if (!x.empty()) x[rng_.below(x.size())] = static_cast<std::uint8_t>(rng_.next());
        break;
      case 2:  // interesting value, in place
        overwrite(x, values_[rng_.below(values_.size())]);
        break;
      case 3:  // interesting value, inserted
        insert(x, values_[rng_.below(values_.size())]);
        break;
      case 4: {  // random bytes inserted
        Input r(1 + rng_.below(8));
        for (auto& b : r) b = static_cast<std::uint8_t>(rng_.next());
        insert(x, r);
        break;
      }
      case 5:  // erase a range
        if (!x.empty()) {
          const std::size_t at = rng_.below(x.size());
          const std::size_t n = 1 + rng_.below(std::min<std::size_t>(x.size() - at, 16));
          x.erase(x.begin() + static_cast<std::ptrdiff_t>(at), x.begin() + static_cast<std::ptrdiff_t>(at + n));
        }
        break;
      case 6:  // copy a range of itself elsewhere
        if (!x.empty()) {
          const std::size_t at = rng_.below(x.size());
          const std::size_t n = 1 + rng_.below(std::min<std::size_t>(x.size() - at, 32));
          insert(x, Input(x.begin() + static_cast<std::ptrdiff_t>(at), x.begin() + static_cast<std::ptrdiff_t>(at + n)));
        }
        break;
      case 7:  // splice: a piece of another corpus input
        if (!corpus.empty()) {
          const Input& o = corpus[rng_.below(corpus.size())];
          if (!o.empty()) {
            const std::size_t at = rng_.below(o.size());
            const std::size_t n = 1 + rng_.below(std::min<std::size_t>(o.size() - at, 64));
            Input piece(o.begin() + static_cast<std::ptrdiff_t>(at), o.begin() + static_cast<std::ptrdiff_t>(at + n));
            if (rng_.below(2)) insert(x, piece);
            else overwrite(x, piece);
          }
        }
        break;
      case 8:  // truncate
        if (!x.empty()) x.resize(rng_.below(x.size()));
        break;
      default:  // dictionary token
        if (!dict_.empty()) {
          const Input& t = dict_[rng_.below(dict_.size())];
          if (rng_.below(2)) insert(x, t);
          else overwrite(x, t);
        } else {
          insert(x, values_[rng_.below(values_.size())]);
        }
        break;
    }
  }

  Rng rng_;
  std::size_t max_len_;
  std::vector<Input> dict_;
  std::vector<Input> values_;
};

bool flag(const char* arg, const char* name, std::string& value) {
  const std::size_t n = std::strlen(name);
  if (std::strncmp(arg, name, n) != 0) return false;
  value = arg + n;
  return true;
}

void run_one(const Input& x, unsigned timeout_s) {
  g_data = x.data();
  g_size = x.size();
  if (timeout_s) alarm(timeout_s);
  LLVMFuzzerTestOneInput(x.data(), x.size());
  if (timeout_s) alarm(0);
}

}  // namespace

int main(int argc, char** argv) {
  std::uint64_t runs = 10000, seed = 1;
  std::size_t max_len = 4096;
  unsigned timeout_s = 10;
  std::vector<Input> corpus;
  std::vector<Input> dict;
  std::string v;
  const char* env_runs = std::getenv("KAIROS_FUZZ_RUNS");
  if (env_runs) runs = std::strtoull(env_runs, nullptr, 10);
  for (int i = 1; i < argc; ++i) {
    if (flag(argv[i], "-runs=", v)) {
      if (!env_runs) runs = std::strtoull(v.c_str(), nullptr, 10);
    } else if (flag(argv[i], "-seed=", v)) {
      seed = std::strtoull(v.c_str(), nullptr, 10);
    } else if (flag(argv[i], "-max_len=", v)) {
      max_len = std::strtoull(v.c_str(), nullptr, 10);
    } else if (flag(argv[i], "-timeout=", v)) {
      timeout_s = static_cast<unsigned>(std::strtoul(v.c_str(), nullptr, 10));
    } else if (flag(argv[i], "-dict=", v)) {
      dict = read_dict(v);
      if (dict.empty()) {
        std::fprintf(stderr, "fuzz driver: no tokens in dictionary '%s'\n", v.c_str());
        return 3;
      }
    } else if (argv[i][0] == '-') {
      std::fprintf(stderr, "fuzz driver: unknown flag '%s' (use -runs= -seed= -max_len= -timeout= -dict=)\n", argv[i]);
      return 3;
    } else {
      struct stat st {};
      if (stat(argv[i], &st) != 0) {
        std::fprintf(stderr, "fuzz driver: no such corpus file or directory '%s'\n", argv[i]);
        return 3;
      }
      std::vector<std::string> files;
      if (S_ISDIR(st.st_mode)) {
        if (DIR* d = opendir(argv[i])) {
          while (const dirent* e = readdir(d))
            if (e->d_name[0] != '.') files.push_back(std::string(argv[i]) + "/" + e->d_name);
          closedir(d);
        }
        std::sort(files.begin(), files.end());
      } else {
        files.push_back(argv[i]);
      }
      for (const auto& f : files) {
        Input x;
        if (!read_file(f, x)) {
          std::fprintf(stderr, "fuzz driver: cannot read corpus file '%s'\n", f.c_str());
          return 3;
        }
        corpus.push_back(std::move(x));
      }
    }
  }
  std::string self = argv[0];
  self = self.substr(self.find_last_of('/') == std::string::npos ? 0 : self.find_last_of('/') + 1);
  std::snprintf(g_crash_name, sizeof g_crash_name, "crash-%s", self.c_str());
  std::snprintf(g_timeout_name, sizeof g_timeout_name, "timeout-%s", self.c_str());
  for (int sig : {SIGSEGV, SIGABRT, SIGFPE, SIGBUS, SIGILL, SIGALRM}) signal(sig, on_fatal);

  const auto t0 = std::chrono::steady_clock::now();
  for (const Input& x : corpus) run_one(x, timeout_s);
  Mutator m(seed, max_len, std::move(dict));
  for (std::uint64_t k = 0; k < runs; ++k) run_one(m.mutate(corpus), timeout_s);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("fuzz driver: %s: %zu corpus inputs + %llu mutations (seed %llu), no crash, %.2f s\n", self.c_str(),
              corpus.size(), static_cast<unsigned long long>(runs), static_cast<unsigned long long>(seed), s);
  return 0;
}
