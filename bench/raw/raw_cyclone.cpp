// Raw Cyclone DDS ping-pong over the C API (dds_*) and the idlc-generated C
// types of idl/kairos.idl: the baseline of `kairos-bench latency --dds cyclone`.
// Same QoS as kairos's State/Command profiles (reliable with 100 ms max
// blocking, keep-last 1, volatile, automatic liveliness with infinite lease),
// same two-process layout (echo from a listener on the pong side, listener +
// condition variable on the ping side). See raw_common.hpp for the CLI.
#include <dds/dds.h>

#include <atomic>
#include <thread>

#include "kairos.h"  // idlc output of dds/cyclone (kairos_msg_cyclone)
#include "raw_common.hpp"

using namespace kairos_bench_raw;

namespace {

const char* kProg = "kairos-bench-raw-cyclone";

dds_qos_t* state_qos() {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  return q;
}

struct PongCtx {
  dds_entity_t writer = 0;
  std::atomic<std::uint64_t> last{0};
  std::atomic<std::int64_t> last_ns{0};
  std::atomic<bool> any{false};
};

void pong_on_state(dds_entity_t rd, void* arg) {
  auto* ctx = static_cast<PongCtx*>(arg);
  kairos_msg_VehicleState s;
  void* ptrs[1] = {&s};
  dds_sample_info_t info;
  while (dds_take(rd, ptrs, &info, 1, 1) > 0) {
    if (!info.valid_data) continue;
    kairos_msg_Command c{};
    c.id = s.id;
    c.step = s.step;
    c.thrust_n = 4.9;
    c.state_stamp_ns = s.stamp_ns;
    c.stamp_ns = now_ns();
    dds_write(ctx->writer, &c);
    ctx->last.store(s.step);
    ctx->last_ns.store(now_ns());
    ctx->any.store(true);
  }
}

PingState* g_ping = nullptr;

void ping_on_command(dds_entity_t rd, void* arg) {
  const std::size_t vehicle = reinterpret_cast<std::uintptr_t>(arg);
  kairos_msg_Command c;
  void* ptrs[1] = {&c};
  dds_sample_info_t info;
  while (dds_take(rd, ptrs, &info, 1, 1) > 0) {
    if (!info.valid_data) continue;
    g_ping->on_command(vehicle, c.step, c.state_stamp_ns, now_ns());
  }
}

bool matched(dds_entity_t wr, dds_entity_t rd) {
  dds_publication_matched_status_t pm{};
  dds_subscription_matched_status_t sm{};
  dds_get_publication_matched_status(wr, &pm);
  dds_get_subscription_matched_status(rd, &sm);
  return pm.current_count >= 1 && sm.current_count >= 1;
}

std::string topic(int i, const char* what) { return "bench/raw/" + std::to_string(i) + "/" + what; }

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (const int rc = parse_args(argc, argv, a, kProg); rc >= 0) return rc;
  const std::int64_t t0 = now_ns();
  const dds_entity_t pp = dds_create_participant(static_cast<dds_domainid_t>(a.domain), nullptr, nullptr);
  if (pp < 0) {
    std::fprintf(stderr, "%s: dds_create_participant: %s\n", kProg, dds_strretcode(pp));
    return 2;
  }
  dds_qos_t* q = state_qos();
  const std::uint64_t total = static_cast<std::uint64_t>(a.samples + a.warmup);
  const std::int64_t deadline = now_ns() + static_cast<std::int64_t>(a.timeout_s * 1e9);
  int rc = 0;
  if (a.role == "pong") {
    const dds_entity_t t_state = dds_create_topic(pp, &kairos_msg_VehicleState_desc, topic(a.id, "state").c_str(), nullptr, nullptr);
    const dds_entity_t t_cmd = dds_create_topic(pp, &kairos_msg_Command_desc, topic(a.id, "command").c_str(), nullptr, nullptr);
    PongCtx ctx;
    ctx.writer = dds_create_writer(pp, t_cmd, q, nullptr);
    dds_listener_t* l = dds_create_listener(&ctx);
    dds_lset_data_available(l, pong_on_state);
    const dds_entity_t rd = dds_create_reader(pp, t_state, q, l);
    dds_delete_listener(l);
    if (t_state < 0 || t_cmd < 0 || ctx.writer < 0 || rd < 0) {
      std::fprintf(stderr, "%s: create topic/writer/reader failed\n", kProg);
      return 2;
    }
    // Until the last step is answered (+ linger for re-sends), the ping is gone, or timeout.
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      const std::int64_t now = now_ns();
      if (now > deadline) { rc = 2; break; }
      if (ctx.any.load() && ctx.last.load() + 1 >= total && now - ctx.last_ns.load() > 300'000'000) break;
      if (ctx.any.load() && now - ctx.last_ns.load() > 5'000'000'000LL) break;
    }
    dds_set_listener(rd, nullptr);
  } else {
    PingState st;
    g_ping = &st;
    const std::size_t n = static_cast<std::size_t>(a.vehicles);
    std::vector<dds_entity_t> wr(n), rd(n);
    for (std::size_t i = 0; i < n; ++i) {
      const int id = static_cast<int>(i);
      const dds_entity_t t_state = dds_create_topic(pp, &kairos_msg_VehicleState_desc, topic(id, "state").c_str(), nullptr, nullptr);
      const dds_entity_t t_cmd = dds_create_topic(pp, &kairos_msg_Command_desc, topic(id, "command").c_str(), nullptr, nullptr);
      wr[i] = dds_create_writer(pp, t_state, q, nullptr);
      dds_listener_t* l = dds_create_listener(reinterpret_cast<void*>(static_cast<std::uintptr_t>(i)));
      dds_lset_data_available(l, ping_on_command);
      rd[i] = dds_create_reader(pp, t_cmd, q, l);
      dds_delete_listener(l);
      if (t_state < 0 || t_cmd < 0 || wr[i] < 0 || rd[i] < 0) {
        std::fprintf(stderr, "%s: create topic/writer/reader failed\n", kProg);
        return 2;
      }
    }
    if (!wait_all_matched(n, deadline, a, [&](std::size_t i) { return matched(wr[i], rd[i]); }, kProg)) return 2;
    const double matched_s = static_cast<double>(now_ns() - t0) * 1e-9;
    std::vector<kairos_msg_VehicleState> s(n);
    for (std::size_t i = 0; i < n; ++i) {
      s[i] = kairos_msg_VehicleState{};
      s[i].id = static_cast<std::uint32_t>(i);
      s[i].q_wb[0] = 1.0;
    }
    rc = ping_loop(a, n, matched_s, st, [&](std::uint64_t k, std::size_t i) {
      s[i].step = k;
      s[i].t_s = static_cast<double>(k) * 1e-3;
      s[i].stamp_ns = now_ns();
      dds_write(wr[i], &s[i]);
    }, kProg);
    for (auto r : rd) dds_set_listener(r, nullptr);
  }
  dds_delete_qos(q);
  dds_delete(pp);
  return rc;
}
