// kairos-netping: UDP echo ping for the namespace harness (the test hosts have
// no `ping`). The server echoes every datagram and stamps it with how many
// it has received, so the client measures the RTT and both one-way losses:
//
//   kairos-netping --server --port 7777 [--duration-s 60]
//   kairos-netping --client 10.231.7.2 --port 7777 --count 2000 --interval-ms 1
//
// Client output (one line, key=value):
//   netping sent=2000 server_rx=1981 received=1961 loss_fwd_pct=0.95 loss_back_pct=1.01
//           loss_rtt_pct=1.95 rtt_min_ms=10.1 rtt_avg_ms=10.3 rtt_p50_ms=10.2 rtt_p99_ms=10.9 rtt_max_ms=11.4
// Exit codes: 0 at least one reply, 1 no reply, 2 socket error, 3 usage.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace {

volatile sig_atomic_t g_stop = 0;
void on_stop(int) { g_stop = 1; }

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

struct Wire {
  std::uint32_t magic;
  std::uint32_t seq;
  std::uint64_t session;  // per client run: the server counts receptions per session
  std::int64_t sent_ns;
  std::uint64_t server_rx;
};
constexpr std::uint32_t kMagic = 0x6b6e7067;  // "knpg"

// Large buffers: on a loaded host a descheduled peer must not turn into loss.
void big_buffers(int fd) {
  int buf = 4 << 20;
  if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &buf, sizeof buf) != 0)
    (void)setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
  if (setsockopt(fd, SOL_SOCKET, SO_SNDBUFFORCE, &buf, sizeof buf) != 0)
    (void)setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &buf, sizeof buf);
}

int run_server(int port, double duration_s) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return 2;
  big_buffers(fd);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    std::fprintf(stderr, "kairos-netping: bind :%d: %s\n", port, std::strerror(errno));
    close(fd);
    return 2;
  }
  std::printf("netping server READY port=%d\n", port);
  std::fflush(stdout);
  std::uint64_t rx = 0;
  std::map<std::uint64_t, std::uint64_t> per_session;
  const std::int64_t deadline = mono_ns() + static_cast<std::int64_t>(duration_s * 1e9);
  std::vector<unsigned char> buf(65536);
  while (!g_stop && mono_ns() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    sockaddr_in from{};
    socklen_t fl = sizeof from;
    const ssize_t n = recvfrom(fd, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &fl);
    if (n < static_cast<ssize_t>(sizeof(Wire))) continue;
    Wire w{};
    std::memcpy(&w, buf.data(), sizeof w);
    if (w.magic != kMagic) continue;
    ++rx;
    w.server_rx = ++per_session[w.session];
    std::memcpy(buf.data(), &w, sizeof w);
    (void)sendto(fd, buf.data(), static_cast<std::size_t>(n), 0, reinterpret_cast<sockaddr*>(&from), fl);
  }
  std::printf("netping server received=%llu\n", static_cast<unsigned long long>(rx));
  close(fd);
  return 0;
}

double pct(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const auto i = static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1) + 0.5);
  return sorted[std::min(i, sorted.size() - 1)];
}

int run_client(const std::string& host, int port, int count, double interval_ms, int size, int wait_ms) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return 2;
  big_buffers(fd);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &to.sin_addr) != 1) {
    std::fprintf(stderr, "kairos-netping: '%s' is not an IPv4 address\n", host.c_str());
    return 3;
  }
  if (connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0) {
    std::fprintf(stderr, "kairos-netping: connect: %s\n", std::strerror(errno));
    return 2;
  }
  std::vector<unsigned char> out(static_cast<std::size_t>(std::max<int>(size, sizeof(Wire)))), in(65536);
  std::vector<char> seen(static_cast<std::size_t>(count), 0);
  std::vector<double> rtts;
  std::uint64_t server_rx = 0;
  int sent = 0;
  const auto interval_ns = static_cast<std::int64_t>(interval_ms * 1e6);
  std::int64_t next = mono_ns();
  const std::int64_t first_send = next;
  std::int64_t last_send = next;
  std::int64_t end = -1;
  const std::uint64_t session = (static_cast<std::uint64_t>(getpid()) << 32) ^ static_cast<std::uint64_t>(mono_ns());
  while (!g_stop) {
    const std::int64_t now = mono_ns();
    if (sent < count && now >= next) {
      Wire w{kMagic, static_cast<std::uint32_t>(sent), session, now, 0};
      std::memcpy(out.data(), &w, sizeof w);
      (void)send(fd, out.data(), out.size(), 0);  // ECONNREFUSED etc.: counted as lost
      ++sent;
      last_send = now;
      next += interval_ns;
      if (sent == count) end = mono_ns() + std::int64_t{wait_ms} * 1'000'000;
      continue;
    }
    if (end >= 0 && (now >= end || static_cast<int>(rtts.size()) == count)) break;
    const std::int64_t until = sent < count ? next : end;
    const std::int64_t wait = std::max<std::int64_t>(0, until - now);
    const timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
    pollfd p{fd, POLLIN, 0};
    if (ppoll(&p, 1, &ts, nullptr) <= 0) continue;
    const ssize_t n = recv(fd, in.data(), in.size(), MSG_DONTWAIT);
    if (n < static_cast<ssize_t>(sizeof(Wire))) continue;
    const std::int64_t t = mono_ns();
    Wire w{};
    std::memcpy(&w, in.data(), sizeof w);
    if (w.magic != kMagic || w.seq >= static_cast<std::uint32_t>(count) || seen[w.seq]) continue;
    seen[w.seq] = 1;
    rtts.push_back(static_cast<double>(t - w.sent_ns) * 1e-6);
    server_rx = std::max(server_rx, w.server_rx);
  }
  close(fd);
  std::vector<double> s = rtts;
  std::sort(s.begin(), s.end());
  double sum = 0;
  for (double r : s) sum += r;
  const double n_sent = std::max(1, sent);
  const double rx = static_cast<double>(rtts.size());
  // server_rx is the count at the last reply that came back: a lower bound
  // on what the server got (exact unless the final replies were lost).
  const double srv = static_cast<double>(server_rx);
  std::printf(
      "netping sent=%d server_rx=%llu received=%zu loss_fwd_pct=%.3f loss_back_pct=%.3f loss_rtt_pct=%.3f "
      "rtt_min_ms=%.3f rtt_avg_ms=%.3f rtt_p50_ms=%.3f rtt_p99_ms=%.3f rtt_max_ms=%.3f send_ms=%.1f\n",
      sent, static_cast<unsigned long long>(server_rx), rtts.size(), 100.0 * (1.0 - srv / n_sent),
      srv > 0 ? 100.0 * (1.0 - rx / srv) : 100.0, 100.0 * (1.0 - rx / n_sent), s.empty() ? 0 : s.front(),
      s.empty() ? 0 : sum / rx, pct(s, 0.5), pct(s, 0.99), s.empty() ? 0 : s.back(),
      static_cast<double>(last_send - first_send) * 1e-6);
  std::fflush(stdout);
  return rtts.empty() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"kairos-netping: UDP echo ping (RTT and one-way loss)"};
  bool server = false;
  std::string client;
  int port = 7777, count = 1000, size = 64, wait_ms = 1000;
  double interval_ms = 1.0, duration_s = 120.0;
  app.add_flag("--server", server, "echo server");
  app.add_option("--client", client, "server IPv4 address (client mode)");
  app.add_option("--port", port, "UDP port")->capture_default_str();
  app.add_option("--count", count, "pings to send")->capture_default_str()->check(CLI::Range(1, 10'000'000));
  app.add_option("--interval-ms", interval_ms, "send interval")->capture_default_str();
  app.add_option("--size", size, "datagram size [bytes]")->capture_default_str()->check(CLI::Range(24, 65000));
  app.add_option("--wait-ms", wait_ms, "wait for late replies after the last ping")->capture_default_str();
  app.add_option("--duration-s", duration_s, "server: stop after this long")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 3;
  }
  if (server == !client.empty()) {
    std::fprintf(stderr, "kairos-netping: give exactly one of --server or --client ADDR\n");
    return 3;
  }
  struct sigaction sa{};
  sa.sa_handler = on_stop;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  if (server) return run_server(port, duration_s);
  return run_client(client, port, count, interval_ms, size, wait_ms);
}
