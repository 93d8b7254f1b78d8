#include "bridge.hpp"

#include <time.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <variant>
#include <vector>

#include "kairos/mcap/foxglove_view.hpp"
#include "kairos/mcap/kairos_cdr.hpp"
#include "kairos/node/exit_codes.hpp"
#include "kairos/passive/subscriptions.hpp"

namespace kairos::bridge {
namespace {

namespace msg = dds::msg;
using Clock = std::chrono::steady_clock;

constexpr std::chrono::milliseconds kBatchPeriod{20};

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000u + static_cast<std::uint64_t>(ts.tv_nsec);
}

using Sample = std::variant<msg::VehicleState, msg::Command, msg::Plan, msg::SwarmState, msg::AgentStatus, msg::TargetFix>;
struct Pending {
  Sample m;
  const std::string* topic;
  std::uint64_t log_ns;
};

// Samples taken on the middleware threads, for the main thread.
class Inbox {
 public:
  template <class T>
  void push(const std::string* topic, const T& m) {
    std::lock_guard<std::mutex> lk(mu_);
    q_.push_back(Pending{m, topic, realtime_ns()});
  }
  void take(std::vector<Pending>& out) {
    out.clear();
    std::lock_guard<std::mutex> lk(mu_);
    out.swap(q_);
  }

 private:
  std::mutex mu_;
  std::vector<Pending> q_;
};

// The readers of every kairos topic, each with its topic's own QoS (bridge.hpp).
using Subscriptions = passive::Subscriptions<Inbox>;

// The live connection as an MCAP-like sink, so the channels of a recording
// (the kairos topics, and FoxgloveView's) are advertised unchanged. Messages
// are collected into `out` for one publish() per batch.
class LiveSink final : public mcap::MessageSink {
 public:
  explicit LiveSink(FoxgloveServer& srv) : srv_(srv) {}

  mcap::SchemaId add_schema(std::string_view name, std::string_view encoding, std::string_view data) override {
    schemas_.push_back({std::string(name), std::string(encoding), std::string(data)});
    return static_cast<mcap::SchemaId>(schemas_.size());
  }
  mcap::ChannelId add_channel(std::string_view topic, std::string_view encoding, mcap::SchemaId schema,
                              const std::map<std::string, std::string>& = {}) override {
    const Schema& s = schemas_.at(schema - 1);
    channels_.push_back(srv_.add_channel({std::string(topic), std::string(encoding), s.name, s.data, s.encoding}));
    return static_cast<mcap::ChannelId>(channels_.size() - 1);
  }
  void write(mcap::ChannelId channel, std::uint32_t, std::uint64_t log_ns, std::uint64_t, const std::uint8_t* data,
             std::size_t size) override {
    out_.push_back({channels_.at(channel), log_ns, std::make_shared<const std::vector<std::uint8_t>>(data, data + size)});
  }
  using MessageSink::write;

  void flush() {
    srv_.publish(std::move(out_));
    out_.clear();
  }

 private:
  struct Schema { std::string name, encoding, data; };
  FoxgloveServer& srv_;
  std::vector<Schema> schemas_;
  std::vector<ChannelId> channels_;
  std::vector<Outgoing> out_;
};

// Each sample onto its topic's channel (created on first use, as in a
// recording), and into the Foxglove view.
class Forwarder {
 public:
  Forwarder(LiveSink& sink, double viz_rate_hz) : sink_(sink) {
    if (viz_rate_hz > 0) {
      mcap::FoxgloveViewOptions vo;
      vo.rate_hz = viz_rate_hz;
      view_.emplace(sink, vo);
    }
  }
  void forward(const Pending& p) {
    std::visit([&](const auto& m) {
      using T = std::decay_t<decltype(m)>;
      mcap::to_cdr(m, buf_);
      sink_.write(channel(*p.topic, mcap::kSchemaName<T>), 0, p.log_ns, 0, buf_);
      learn(m);
      if (view_) {
        feed(m);
        view_->tick(p.log_ns);
      }
    }, p.m);
  }
  std::uint32_t swarm_size() const { return swarm_size_; }

 private:
  mcap::ChannelId channel(const std::string& topic, std::string_view schema_name) {
    if (auto it = channels_.find(topic); it != channels_.end()) return it->second;
    auto s = schemas_.find(std::string(schema_name));
    if (s == schemas_.end())
      s = schemas_.emplace(std::string(schema_name), sink_.add_schema(schema_name, "omgidl", mcap::kairos_idl())).first;
    return channels_.emplace(topic, sink_.add_channel(topic, mcap::kCdrEncoding, s->second)).first->second;
  }
  void learn(const msg::SwarmState& m) { swarm_size_ = std::max(swarm_size_, m.n_total); }
  void learn(const msg::Plan& m) { swarm_size_ = std::max(swarm_size_, m.n_vehicles); }
  template <class T> void learn(const T&) {}
  void feed(const msg::VehicleState& m) { view_->state(m); }
  void feed(const msg::Command& m) { view_->command(m); }
  void feed(const msg::Plan& m) { view_->plan(m); }
  template <class T> void feed(const T&) {}

  LiveSink& sink_;
  std::optional<mcap::FoxgloveView> view_;
  std::unordered_map<std::string, mcap::SchemaId> schemas_;  // by schema name
  std::unordered_map<std::string, mcap::ChannelId> channels_;  // by topic
  std::vector<std::uint8_t> buf_;
  std::uint32_t swarm_size_ = 0;
};

}  // namespace

int run(const BridgeOptions& o, const std::atomic<bool>& stop) {
  FoxgloveServer server(o.server);  // first: a port in use fails before DDS starts
  LiveSink sink(server);
  Forwarder forwarder(sink, o.viz_rate_hz);

  dds::ParticipantOptions po;
  po.name = "kairos-foxglove";
  po.security = o.security;
  auto participant = dds::make_participant(o.vendor, o.domain, po);
  Inbox inbox;
  std::optional<Subscriptions> subs;
  subs.emplace(*participant, inbox);
  subs->add_vehicles_below(o.vehicles);
  std::fprintf(stderr, "kairos-foxglove: domain %d (%s), %zu topics (vehicles 0..%u), on ws://%s:%u "
               "(Foxglove: Open connection, Foxglove WebSocket)\n", o.domain, dds::to_string(o.vendor), subs->count(),
               subs->vehicles() - 1, o.server.address.c_str(), static_cast<unsigned>(server.port()));
  if (!o.ready_file.empty()) std::ofstream(o.ready_file) << server.port() << "\n";

  const auto t0 = Clock::now();
  int code = node::kExitOk;
  std::vector<Pending> batch;
  for (;;) {
    std::this_thread::sleep_for(kBatchPeriod);
    inbox.take(batch);
    for (const Pending& p : batch) forwarder.forward(p);
    sink.flush();
    if (forwarder.swarm_size() > subs->vehicles()) {
      std::fprintf(stderr, "kairos-foxglove: the swarm has %u vehicles: subscribing ids %u..%u\n", forwarder.swarm_size(),
                   subs->vehicles(), forwarder.swarm_size() - 1);
      subs->add_vehicles_below(forwarder.swarm_size());
    }
    if (stop.load()) {
      code = node::kExitInterrupted;
      break;
    }
    if (o.duration_s > 0 && std::chrono::duration<double>(Clock::now() - t0).count() >= o.duration_s) break;
  }
  subs.reset();  // no callback after this
  server.stop();
  std::fprintf(stderr, "kairos-foxglove: %llu messages sent to clients, %llu dropped (slow client)\n",
               static_cast<unsigned long long>(server.sent()), static_cast<unsigned long long>(server.dropped()));
  return code;
}

}  // namespace kairos::bridge
