// Raw Fast DDS 2.9 ping-pong over DomainParticipant / DataWriter / DataReader
// and the fastddsgen types of idl/kairos.idl: the baseline of
// `kairos-bench latency --dds fastdds`. Same QoS as kairos's State/Command
// profiles (reliable, 100 ms max blocking, keep-last 1, volatile, XCDR1,
// data-sharing off: keyed types) and the same transport as kairos's Fast DDS
// backend by default (UDPv4 only, no SHM; --shm keeps Fast DDS's builtin
// SHM+UDP transports to show what SHM would give). Same two-process layout as
// the Cyclone one (see raw_common.hpp).
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <atomic>
#include <memory>
#include <thread>

#include "kairos.h"  // fastddsgen output (kairos_fastdds_types)
#include "kairosPubSubTypes.h"
#include "raw_common.hpp"

using namespace kairos_bench_raw;
namespace fd = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

const char* kProg = "kairos-bench-raw-fastdds";

template <class Q>
void common_qos(Q& q) {
  q.reliability().kind = fd::RELIABLE_RELIABILITY_QOS;
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 100'000'000);
  q.durability().kind = fd::VOLATILE_DURABILITY_QOS;
  q.history().kind = fd::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.data_sharing().off();
}

struct PongListener : fd::DataReaderListener {
  fd::DataWriter* writer = nullptr;
  std::atomic<std::uint64_t> last{0};
  std::atomic<std::int64_t> last_ns{0};
  std::atomic<bool> any{false};
  kairos::msg::VehicleState s;
  kairos::msg::Command c;
  void on_data_available(fd::DataReader* rd) override {
    fd::SampleInfo info;
    while (rd->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      c.id(s.id());
      c.step(s.step());
      c.thrust_n(4.9);
      c.state_stamp_ns(s.stamp_ns());
      c.stamp_ns(now_ns());
      writer->write(&c);
      last.store(s.step());
      last_ns.store(now_ns());
      any.store(true);
    }
  }
};

struct PingListener : fd::DataReaderListener {
  PingState* st = nullptr;
  std::size_t vehicle = 0;
  kairos::msg::Command c;
  void on_data_available(fd::DataReader* rd) override {
    fd::SampleInfo info;
    while (rd->take_next_sample(&c, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      st->on_command(vehicle, c.step(), c.state_stamp_ns(), now_ns());
    }
  }
};

bool matched(fd::DataWriter* wr, fd::DataReader* rd) {
  fd::PublicationMatchedStatus pm;
  fd::SubscriptionMatchedStatus sm;
  wr->get_publication_matched_status(pm);
  rd->get_subscription_matched_status(sm);
  return pm.current_count >= 1 && sm.current_count >= 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  bool shm = false;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--shm") == 0) shm = true;
    else rest.push_back(argv[i]);
  }
  if (const int rc = parse_args(static_cast<int>(rest.size()), rest.data(), a, kProg); rc >= 0) return rc;

  const std::int64_t t0 = now_ns();
  auto* factory = fd::DomainParticipantFactory::get_instance();
  fd::DomainParticipantQos pq = fd::PARTICIPANT_QOS_DEFAULT;
  pq.name(std::string("bench-raw-") + a.role);
  if (!shm) {
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    pq.transport().use_builtin_transports = false;
    pq.transport().user_transports.push_back(udp);
  }
  fd::DomainParticipant* pp = factory->create_participant(static_cast<fd::DomainId_t>(a.domain), pq);
  if (!pp) {
    std::fprintf(stderr, "%s: create_participant failed\n", kProg);
    return 2;
  }
  fd::TypeSupport ts_state(new kairos::msg::VehicleStatePubSubType());
  fd::TypeSupport ts_cmd(new kairos::msg::CommandPubSubType());
  ts_state.register_type(pp);
  ts_cmd.register_type(pp);
  fd::Publisher* pub = pp->create_publisher(fd::PUBLISHER_QOS_DEFAULT);
  fd::Subscriber* sub = pp->create_subscriber(fd::SUBSCRIBER_QOS_DEFAULT);
  if (!pub || !sub) {
    std::fprintf(stderr, "%s: publisher/subscriber creation failed\n", kProg);
    return 2;
  }
  auto topic = [&](int i, const char* what, fd::TypeSupport& ts) {
    return pp->create_topic("bench/raw/" + std::to_string(i) + "/" + what, ts.get_type_name(), fd::TOPIC_QOS_DEFAULT);
  };
  fd::DataWriterQos wq = pub->get_default_datawriter_qos();
  common_qos(wq);
  wq.representation().m_value.clear();
  wq.representation().m_value.push_back(fd::XCDR_DATA_REPRESENTATION);
  fd::DataReaderQos rq = sub->get_default_datareader_qos();
  common_qos(rq);

  const std::uint64_t total = static_cast<std::uint64_t>(a.samples + a.warmup);
  const std::int64_t deadline = now_ns() + static_cast<std::int64_t>(a.timeout_s * 1e9);
  int rc = 0;
  if (a.role == "pong") {
    PongListener lis;
    fd::Topic* t_state = topic(a.id, "state", ts_state);
    fd::Topic* t_cmd = topic(a.id, "command", ts_cmd);
    lis.writer = t_cmd ? pub->create_datawriter(t_cmd, wq) : nullptr;
    fd::DataReader* rd = t_state ? sub->create_datareader(t_state, rq, &lis, fd::StatusMask::data_available()) : nullptr;
    if (!lis.writer || !rd) {
      std::fprintf(stderr, "%s: create topic/writer/reader failed\n", kProg);
      return 2;
    }
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      const std::int64_t now = now_ns();
      if (now > deadline) { rc = 2; break; }
      if (lis.any.load() && lis.last.load() + 1 >= total && now - lis.last_ns.load() > 300'000'000) break;
      if (lis.any.load() && now - lis.last_ns.load() > 5'000'000'000LL) break;
    }
    rd->set_listener(nullptr);
  } else {
    PingState st;
    const std::size_t n = static_cast<std::size_t>(a.vehicles);
    std::vector<std::unique_ptr<PingListener>> lis(n);
    std::vector<fd::DataWriter*> wr(n, nullptr);
    std::vector<fd::DataReader*> rd(n, nullptr);
    for (std::size_t i = 0; i < n; ++i) {
      lis[i] = std::make_unique<PingListener>();
      lis[i]->st = &st;
      lis[i]->vehicle = i;
      fd::Topic* t_state = topic(static_cast<int>(i), "state", ts_state);
      fd::Topic* t_cmd = topic(static_cast<int>(i), "command", ts_cmd);
      wr[i] = t_state ? pub->create_datawriter(t_state, wq) : nullptr;
      rd[i] = t_cmd ? sub->create_datareader(t_cmd, rq, lis[i].get(), fd::StatusMask::data_available()) : nullptr;
      if (!wr[i] || !rd[i]) {
        std::fprintf(stderr, "%s: create topic/writer/reader failed\n", kProg);
        return 2;
      }
    }
    if (!wait_all_matched(n, deadline, a, [&](std::size_t i) { return matched(wr[i], rd[i]); }, kProg)) return 2;
    const double matched_s = static_cast<double>(now_ns() - t0) * 1e-9;
    std::vector<kairos::msg::VehicleState> s(n);
    for (std::size_t i = 0; i < n; ++i) {
      s[i].id(static_cast<std::uint32_t>(i));
      s[i].q_wb()[0] = 1.0;
    }
    rc = ping_loop(a, n, matched_s, st, [&](std::uint64_t k, std::size_t i) {
      s[i].step(k);
      s[i].t_s(static_cast<double>(k) * 1e-3);
      s[i].stamp_ns(now_ns());
      wr[i]->write(&s[i]);
    }, kProg);
    for (auto* r : rd) r->set_listener(nullptr);
  }
  pp->delete_contained_entities();
  factory->delete_participant(pp);
  return rc;
}
