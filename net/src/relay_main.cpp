// kairos-netem: a userspace L2 relay between two interfaces (typically the
// ends of two veth pairs) that adds one-way delay, jitter, random loss and a
// rate limit, independently per direction. For kernels without sch_netem.
//
//   host ns: eth0 ==veth== [IF_A] kairos-netem [IF_B] ==veth== bridge
//
// Frames are read from AF_PACKET raw sockets bound to each interface with
// PACKET_VNET_HDR, so the virtio-net header (checksum-offload and GSO
// metadata) travels with every frame and the kernel completes checksums on
// re-injection; without it, frames whose checksum was left to the "hardware"
// would leave with bad checksums and UDP (DDS discovery) would be dropped.
//
// Exit codes: 0 ok (stopped by SIGINT/SIGTERM or --duration-s), 2 socket or
// interface error, 3 usage.
#include <arpa/inet.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "kairos/net/netem.hpp"

namespace {

using kairos::net::DirectionConfig;
// struct virtio_net_hdr (linux/virtio_net.h, not includable from C++: a field is
// named `class`): flags, gso_type, hdr_len, gso_size, csum_start, csum_offset.
constexpr std::size_t kVnetHdrLen = 10;
using Frame = std::vector<unsigned char>;
using Link = kairos::net::Link<Frame>;

volatile sig_atomic_t g_stop = 0;
volatile sig_atomic_t g_stats = 0;
void on_stop(int) { g_stop = 1; }
void on_stats(int) { g_stats = 1; }

std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

// Raw socket on one interface. Created with protocol 0 (receives nothing)
// and bound with ETH_P_ALL + ifindex, so no frame of another interface
// slips in between socket() and bind().
int open_port(const std::string& ifname, std::string& err) {
  const unsigned idx = if_nametoindex(ifname.c_str());
  if (idx == 0) {
    err = "no interface '" + ifname + "': " + std::strerror(errno);
    return -1;
  }
  const int fd = socket(AF_PACKET, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    err = std::string("socket(AF_PACKET): ") + std::strerror(errno) + " (needs CAP_NET_RAW)";
    return -1;
  }
  int one = 1;
  if (setsockopt(fd, SOL_PACKET, PACKET_VNET_HDR, &one, sizeof one) != 0) {
    err = std::string("PACKET_VNET_HDR: ") + std::strerror(errno);
    close(fd);
    return -1;
  }
#ifdef PACKET_IGNORE_OUTGOING
  (void)setsockopt(fd, SOL_PACKET, PACKET_IGNORE_OUTGOING, &one, sizeof one);  // >= 4.20; else filtered below
#endif
  int buf = 4 << 20;
  (void)setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &buf, sizeof buf);
  (void)setsockopt(fd, SOL_SOCKET, SO_SNDBUFFORCE, &buf, sizeof buf);
  sockaddr_ll sll{};
  sll.sll_family = AF_PACKET;
  sll.sll_protocol = htons(ETH_P_ALL);
  sll.sll_ifindex = static_cast<int>(idx);
  if (bind(fd, reinterpret_cast<sockaddr*>(&sll), sizeof sll) != 0) {
    err = "bind(" + ifname + "): " + std::strerror(errno);
    close(fd);
    return -1;
  }
  packet_mreq mr{};
  mr.mr_ifindex = static_cast<int>(idx);
  mr.mr_type = PACKET_MR_PROMISC;
  (void)setsockopt(fd, SOL_PACKET, PACKET_ADD_MEMBERSHIP, &mr, sizeof mr);
  return fd;
}

struct Options {
  std::string if_a, if_b;
  // Common values (both directions) and per-direction overrides, as text.
  std::string delay = "0", jitter = "0", loss = "0", rate = "0";
  std::string delay_ab, delay_ba, jitter_ab, jitter_ba, loss_ab, loss_ba, rate_ab, rate_ba;
  std::int64_t burst = 0, burst_ab = -1, burst_ba = -1;
  std::size_t limit = 10000;
  std::string max_backlog = "1s";
  bool reorder = false;
  std::uint64_t seed = 1;
  double duration_s = 3600.0;
  bool quiet = false;
  int rt_priority = 0;
};

bool build(const Options& o, bool ab, DirectionConfig& c, std::string& err) {
  auto pick = [&](const std::string& common, const std::string& dir_ab, const std::string& dir_ba) {
    const std::string& d = ab ? dir_ab : dir_ba;
    return d.empty() ? common : d;
  };
  const char* dir = ab ? "a->b" : "b->a";
  const std::string delay = pick(o.delay, o.delay_ab, o.delay_ba);
  const std::string jitter = pick(o.jitter, o.jitter_ab, o.jitter_ba);
  const std::string loss = pick(o.loss, o.loss_ab, o.loss_ba);
  const std::string rate = pick(o.rate, o.rate_ab, o.rate_ba);
  if (!kairos::net::parse_duration_ns(delay, c.delay_ns)) err = std::string(dir) + ": bad delay '" + delay + "' (e.g. 5ms)";
  else if (!kairos::net::parse_duration_ns(jitter, c.jitter_ns)) err = std::string(dir) + ": bad jitter '" + jitter + "'";
  else if (!kairos::net::parse_probability(loss, c.loss)) err = std::string(dir) + ": bad loss '" + loss + "' (e.g. 1%)";
  else if (!kairos::net::parse_rate_bps(rate, c.rate_bits_per_s)) err = std::string(dir) + ": bad rate '" + rate + "' (e.g. 10mbit)";
  else if (!kairos::net::parse_duration_ns(o.max_backlog, c.max_backlog_ns)) err = "bad --max-backlog '" + o.max_backlog + "'";
  if (!err.empty()) return false;
  const std::int64_t burst = ab ? o.burst_ab : o.burst_ba;
  c.burst_bytes = burst >= 0 ? burst : o.burst;
  c.limit_frames = o.limit;
  c.reorder = o.reorder;
  return true;
}

void print_counters(const Link& ab, const Link& ba, const char* when) {
  std::printf("kairos-netem: %s a->b %s\n", when, kairos::net::describe(ab.counters()).c_str());
  std::printf("kairos-netem: %s b->a %s\n", when, kairos::net::describe(ba.counters()).c_str());
  std::fflush(stdout);
}

struct Port {
  int fd = -1;
  std::string name;
};

// Sends every due frame of `link` out of `out`.
void release_due(Link& link, const Port& out, std::int64_t now) {
  while (link.due(now)) {
    Frame f = link.pop(now);
    const ssize_t n = send(out.fd, f.data(), f.size(), MSG_DONTWAIT);
    if (n < 0) link.count_tx_drop();
  }
}

// Reads what is pending on `in` (bounded batch) into `link`.
void drain(const Port& in, Link& link, std::vector<unsigned char>& buf) {
  for (int i = 0; i < 512; ++i) {
    sockaddr_ll from{};
    socklen_t fl = sizeof from;
    const ssize_t n = recvfrom(in.fd, buf.data(), buf.size(), MSG_DONTWAIT, reinterpret_cast<sockaddr*>(&from), &fl);
    if (n < 0) return;  // EAGAIN (or a transient error): back to poll
    if (from.sll_pkttype == PACKET_OUTGOING) continue;  // our own transmissions
    if (static_cast<std::size_t>(n) <= kVnetHdrLen) continue;
    const std::int64_t now = mono_ns();
    const auto frame_bytes = static_cast<std::int64_t>(static_cast<std::size_t>(n) - kVnetHdrLen);
    link.offer(now, frame_bytes, Frame(buf.begin(), buf.begin() + n));
  }
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"kairos-netem: userspace L2 relay with delay, jitter, loss and rate limit per direction"};
  app.add_option("--if-a,-a", o.if_a, "first interface")->required();
  app.add_option("--if-b,-b", o.if_b, "second interface")->required();
  app.add_option("--delay", o.delay, "one-way delay, both directions (5ms, 200us, 0)")->capture_default_str();
  app.add_option("--jitter", o.jitter, "uniform jitter +-J around the delay")->capture_default_str();
  app.add_option("--loss", o.loss, "random loss per frame (1%, 0.01)")->capture_default_str();
  app.add_option("--rate", o.rate, "token-bucket rate (10mbit, 500kbit; 0 = unlimited)")->capture_default_str();
  app.add_option("--burst", o.burst, "token-bucket depth [bytes] (0 = max(2 frames, 1 ms at rate))")->capture_default_str();
  app.add_option("--delay-ab", o.delay_ab, "override for a->b");
  app.add_option("--delay-ba", o.delay_ba, "override for b->a");
  app.add_option("--jitter-ab", o.jitter_ab, "override for a->b");
  app.add_option("--jitter-ba", o.jitter_ba, "override for b->a");
  app.add_option("--loss-ab", o.loss_ab, "override for a->b");
  app.add_option("--loss-ba", o.loss_ba, "override for b->a");
  app.add_option("--rate-ab", o.rate_ab, "override for a->b");
  app.add_option("--rate-ba", o.rate_ba, "override for b->a");
  app.add_option("--burst-ab", o.burst_ab, "override for a->b");
  app.add_option("--burst-ba", o.burst_ba, "override for b->a");
  app.add_option("--limit", o.limit, "frames held per direction before tail drop")->capture_default_str();
  app.add_option("--max-backlog", o.max_backlog, "drop when the shaper would hold a frame longer")->capture_default_str();
  app.add_flag("--reorder", o.reorder, "let jitter reorder frames (default: FIFO per direction)");
  app.add_option("--seed", o.seed, "PRNG seed (direction b->a uses seed+1)")->capture_default_str();
  app.add_option("--duration-s", o.duration_s, "stop after this long (bounded run time)")->capture_default_str();
  app.add_flag("--quiet,-q", o.quiet, "no READY line");
  app.add_option("--rt-priority", o.rt_priority,
                 "SCHED_FIFO priority 1-99 (a wire is not starved by the CPU load of the hosts under test; 0 = normal)")
      ->check(CLI::Range(0, 99));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 3;
  }
  DirectionConfig cab, cba;
  std::string err;
  if (!build(o, true, cab, err) || !build(o, false, cba, err)) {
    std::fprintf(stderr, "kairos-netem: %s\n", err.c_str());
    return 3;
  }
  if (o.if_a == o.if_b) {
    std::fprintf(stderr, "kairos-netem: --if-a and --if-b must differ\n");
    return 3;
  }

  // Signals are blocked except inside ppoll: no lost wake-up between the
  // flag check and the wait.
  sigset_t block, orig;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGUSR1);
  sigprocmask(SIG_BLOCK, &block, &orig);
  struct sigaction sa{};
  sa.sa_handler = on_stop;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sa.sa_handler = on_stats;
  sigaction(SIGUSR1, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
  (void)prctl(PR_SET_TIMERSLACK, 1000UL, 0, 0, 0);  // 1 us: release times are sub-ms
  std::string sched = "normal";
  if (o.rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = o.rt_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
      sched = "fifo:" + std::to_string(o.rt_priority);
    } else {
      std::fprintf(stderr, "kairos-netem: SCHED_FIFO %d not permitted (%s); running with normal priority\n",
                   o.rt_priority, std::strerror(errno));
    }
  }

  Port a{-1, o.if_a}, b{-1, o.if_b};
  a.fd = open_port(o.if_a, err);
  if (a.fd >= 0) b.fd = open_port(o.if_b, err);
  if (a.fd < 0 || b.fd < 0) {
    std::fprintf(stderr, "kairos-netem: %s\n", err.c_str());
    if (a.fd >= 0) close(a.fd);
    return 2;
  }
  Link ab(cab, o.seed), ba(cba, o.seed + 1);
  if (!o.quiet) {
    std::printf("kairos-netem: READY a=%s b=%s sched=%s a->b: %s | b->a: %s\n", o.if_a.c_str(), o.if_b.c_str(),
                sched.c_str(), kairos::net::describe(cab).c_str(), kairos::net::describe(cba).c_str());
    std::fflush(stdout);
  }

  std::vector<unsigned char> buf(kVnetHdrLen + 65536 + 64);
  const std::int64_t deadline = mono_ns() + static_cast<std::int64_t>(o.duration_s * 1e9);
  pollfd fds[2] = {{a.fd, POLLIN, 0}, {b.fd, POLLIN, 0}};
  int rc = 0;
  while (!g_stop) {
    std::int64_t now = mono_ns();
    if (now >= deadline) break;
    release_due(ab, b, now);
    release_due(ba, a, now);
    if (g_stats) {
      g_stats = 0;
      print_counters(ab, ba, "stats");
    }
    std::int64_t wake = deadline;
    if (!ab.empty()) wake = std::min(wake, ab.next_release_ns());
    if (!ba.empty()) wake = std::min(wake, ba.next_release_ns());
    now = mono_ns();
    const std::int64_t wait = std::max<std::int64_t>(0, wake - now);
    timespec ts{static_cast<time_t>(wait / 1'000'000'000), static_cast<long>(wait % 1'000'000'000)};
    const int n = ppoll(fds, 2, &ts, &orig);
    if (n < 0) {
      if (errno == EINTR) continue;
      std::fprintf(stderr, "kairos-netem: ppoll: %s\n", std::strerror(errno));
      rc = 2;
      break;
    }
    for (auto& p : fds) {
      if (p.revents & (POLLERR | POLLNVAL)) {
        // POLLERR on a packet socket: e.g. the interface went away.
        std::fprintf(stderr, "kairos-netem: interface %s: socket error (interface removed?)\n",
                     p.fd == a.fd ? a.name.c_str() : b.name.c_str());
        g_stop = 1;
        rc = 2;
      }
    }
    if (fds[0].revents & POLLIN) drain(a, ab, buf);
    if (fds[1].revents & POLLIN) drain(b, ba, buf);
  }
  ab.discard_all();
  ba.discard_all();
  print_counters(ab, ba, "exit");
  close(a.fd);
  close(b.fd);
  return rc;
}
