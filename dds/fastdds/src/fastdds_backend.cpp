// Fast DDS 2.9 backend of the kairos DDS API.
//
// One DomainParticipant (+ one Publisher and one Subscriber) per kairos
// Participant. Generated types (fastddsgen, kairos::msg::*) are used only in
// here; writers/readers convert from/to the plain kairos::dds::msg structs.
// The DDS entities are owned by a shared Core that every writer/reader holds,
// so the DomainParticipant outlives all of its endpoints whatever the order in
// which the user drops them.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <condition_variable>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <string>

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

#include "fastdds_convert.hpp"
#include "fastdds_qos.hpp"
#include "kairos/dds/backend.hpp"

namespace kairos::dds::fastdds {

namespace fd = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// Owns the DomainParticipant and its topics. Shared by the Participant and every
// endpoint created from it.
class Core {
 public:
  Core(int domain_id, const ParticipantOptions& options)
      : domain_id_(domain_id), secure_(options.security.enabled()) {
    const fd::DomainParticipantQos qos = participant_qos(domain_id, options);
    participant_ = fd::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fd::DomainId_t>(domain_id), qos, nullptr, fd::StatusMask::none());
    if (participant_ == nullptr && secure_) {
      throw SecurityError("fastdds: create_participant on domain " + std::to_string(domain_id) +
                          " refused the DDS Security files (" + options.security.identity_cert + ", " +
                          options.security.permissions + ")");
    }
    if (participant_ == nullptr) {
      throw Error("fastdds: create_participant failed on domain " + std::to_string(domain_id));
    }
    publisher_ = participant_->create_publisher(fd::PUBLISHER_QOS_DEFAULT, nullptr, fd::StatusMask::none());
    subscriber_ = participant_->create_subscriber(fd::SUBSCRIBER_QOS_DEFAULT, nullptr, fd::StatusMask::none());
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      destroy();
      throw Error("fastdds: create_publisher/create_subscriber failed on domain " + std::to_string(domain_id));
    }
  }
  ~Core() { destroy(); }
  Core(const Core&) = delete;
  Core& operator=(const Core&) = delete;

  int domain_id() const { return domain_id_; }
  // An endpoint refused under DDS Security is refused by access control.
  [[noreturn]] void endpoint_failed(const std::string& what) const {
    if (secure_) throw SecurityError("fastdds: " + what + ": not allowed by the permissions (DDS Security)");
    throw Error("fastdds: " + what + " failed");
  }
  fd::Publisher* publisher() const { return publisher_; }
  fd::Subscriber* subscriber() const { return subscriber_; }

  // Topic for (name, type), created on first use; one Topic object per name.
  template <class Plain>
  fd::Topic* acquire_topic(const std::string& name) {
    using C = Convert<Plain>;
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string tname = type_name(C::type);
    if (registered_.count(tname) == 0) {
      fd::TypeSupport ts(new LockedPubSubType<typename C::PubSub>());
      if (ts.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
        throw Error("fastdds: register_type failed for " + tname);
      }
      registered_.insert({tname, ts});
    }
    auto it = topics_.find(name);
    if (it != topics_.end()) {
      if (it->second.topic->get_type_name() != tname) {
        throw Error("fastdds: topic '" + name + "' already exists with type " + it->second.topic->get_type_name());
      }
      ++it->second.refs;
      return it->second.topic;
    }
    fd::Topic* t = participant_->create_topic(name, tname, fd::TOPIC_QOS_DEFAULT, nullptr, fd::StatusMask::none());
    if (t == nullptr) endpoint_failed("create_topic on topic '" + name + "'");
    topics_.emplace(name, TopicEntry{t, 1});
    return t;
  }

  void release_topic(fd::Topic* t) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = topics_.begin(); it != topics_.end(); ++it) {
      if (it->second.topic == t) {
        if (--it->second.refs == 0) {
          participant_->delete_topic(t);
          topics_.erase(it);
        }
        return;
      }
    }
  }

 private:
  struct TopicEntry {
    fd::Topic* topic;
    int refs;
  };

  void destroy() {
    if (participant_ == nullptr) return;
    participant_->delete_contained_entities();
    fd::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    participant_ = nullptr;
  }

  int domain_id_;
  bool secure_;
  fd::DomainParticipant* participant_ = nullptr;
  fd::Publisher* publisher_ = nullptr;
  fd::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, fd::TypeSupport> registered_;
  std::map<std::string, TopicEntry> topics_;
};

// ---------------------------------------------------------------- writer ----

class WriterListener : public fd::DataWriterListener {
 public:
  void on_publication_matched(fd::DataWriter*, const fd::PublicationMatchedStatus& s) override {
    matched.store(s.current_count);
  }
  std::atomic<int> matched{0};
};

template <class Plain>
class FastWriter final : public backend::WriterImpl {
  using C = Convert<Plain>;

 public:
  FastWriter(std::shared_ptr<Core> core, const std::string& topic, QosProfile profile)
      : core_(std::move(core)), topic_name_(topic) {
    topic_ = core_->acquire_topic<Plain>(topic);
    fd::DataWriterQos q = core_->publisher()->get_default_datawriter_qos();
    apply(qos_spec(profile), q);
    writer_ = core_->publisher()->create_datawriter(topic_, q, &listener_, fd::StatusMask::publication_matched());
    if (writer_ == nullptr) {
      core_->release_topic(topic_);
      core_->endpoint_failed("create_datawriter on topic '" + topic + "'");
    }
  }
  ~FastWriter() override {
    writer_->set_listener(nullptr);
    core_->publisher()->delete_datawriter(writer_);
    core_->release_topic(topic_);
  }
  FastWriter(const FastWriter&) = delete;
  FastWriter& operator=(const FastWriter&) = delete;

  void write(const void* sample) override {
    std::lock_guard<std::mutex> lock(mutex_);
    C::to_gen(*static_cast<const Plain*>(sample), scratch_);
    if (!writer_->write(&scratch_)) {
      throw Error("fastdds: write failed on topic '" + topic_name_ + "' (timeout or resources exhausted)");
    }
  }
  int matched_count() const override { return listener_.matched.load(); }
  bool wait_for_acks(std::chrono::nanoseconds timeout) override {
    // In slices: Fast DDS 2.9 does not wake a waiter when the last unacknowledging
    // reader goes away (e.g. a reader process that exits right after its last
    // sample), so re-check the matched readers between slices.
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (listener_.matched.load() == 0) return true;  // nobody left to acknowledge
      const auto left = deadline - std::chrono::steady_clock::now();
      const auto slice = std::min<std::chrono::nanoseconds>(std::max<std::chrono::nanoseconds>(left, std::chrono::nanoseconds(0)),
                                                           std::chrono::milliseconds(50));
      const eprosima::fastrtps::Duration_t d(0, static_cast<std::uint32_t>(slice.count()));
      if (writer_->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK) return true;
      if (std::chrono::steady_clock::now() >= deadline) return false;
    }
  }
  bool assert_liveliness() override { return writer_->assert_liveliness() == ReturnCode_t::RETCODE_OK; }

 private:
  std::shared_ptr<Core> core_;
  std::string topic_name_;
  fd::Topic* topic_ = nullptr;
  WriterListener listener_;
  fd::DataWriter* writer_ = nullptr;
  std::mutex mutex_;
  typename C::Gen scratch_;
};

// ---------------------------------------------------------------- reader ----

class ReaderListener : public fd::DataReaderListener {
 public:
  void on_data_available(fd::DataReader*) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++data_seq_;
    }
    cv_.notify_all();
    auto cb = std::atomic_load(&on_data_);
    if (cb && *cb) (*cb)();
  }
  void on_subscription_matched(fd::DataReader*, const fd::SubscriptionMatchedStatus& s) override {
    matched.store(s.current_count);
  }
  void on_liveliness_changed(fd::DataReader*, const fd::LivelinessChangedStatus& s) override {
    LivelinessStatus l;
    l.alive_count = s.alive_count;
    l.not_alive_count = s.not_alive_count;
    l.alive_count_change = s.alive_count_change;
    l.not_alive_count_change = s.not_alive_count_change;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      liveliness_ = l;
    }
    auto cb = std::atomic_load(&on_liveliness_);
    if (cb && *cb) (*cb)(l);
  }

  // True when on_data_available fired since `seq` (updated), false on timeout.
  bool wait_new_data(std::uint64_t& seq, std::chrono::nanoseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool got = cv_.wait_for(lock, timeout, [&] { return data_seq_ != seq; });
    seq = data_seq_;
    return got;
  }
  std::uint64_t data_seq() {
    std::lock_guard<std::mutex> lock(mutex_);
    return data_seq_;
  }
  LivelinessStatus liveliness() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return liveliness_;
  }
  void set_on_data(std::function<void()> cb) {
    std::atomic_store(&on_data_, cb ? std::make_shared<const std::function<void()>>(std::move(cb))
                                    : std::shared_ptr<const std::function<void()>>());
  }
  void set_on_liveliness(std::function<void(const LivelinessStatus&)> cb) {
    using F = std::function<void(const LivelinessStatus&)>;
    std::atomic_store(&on_liveliness_, cb ? std::make_shared<const F>(std::move(cb)) : std::shared_ptr<const F>());
  }

  std::atomic<int> matched{0};

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t data_seq_ = 0;
  LivelinessStatus liveliness_;
  std::shared_ptr<const std::function<void()>> on_data_;
  std::shared_ptr<const std::function<void(const LivelinessStatus&)>> on_liveliness_;
};

template <class Plain>
class FastReader final : public backend::ReaderImpl {
  using C = Convert<Plain>;

 public:
  FastReader(std::shared_ptr<Core> core, const std::string& topic, QosProfile profile)
      : core_(std::move(core)), topic_name_(topic) {
    topic_ = core_->acquire_topic<Plain>(topic);
    fd::DataReaderQos q = core_->subscriber()->get_default_datareader_qos();
    apply(qos_spec(profile), q);
    const fd::StatusMask mask = fd::StatusMask::data_available() << fd::StatusMask::subscription_matched()
                                                                 << fd::StatusMask::liveliness_changed();
    reader_ = core_->subscriber()->create_datareader(topic_, q, &listener_, mask);
    if (reader_ == nullptr) {
      core_->release_topic(topic_);
      core_->endpoint_failed("create_datareader on topic '" + topic + "'");
    }
  }
  ~FastReader() override {
    reader_->set_listener(nullptr);
    core_->subscriber()->delete_datareader(reader_);
    core_->release_topic(topic_);
  }
  FastReader(const FastReader&) = delete;
  FastReader& operator=(const FastReader&) = delete;

  bool take_one(void* sample, SampleInfo* out) override {
    std::lock_guard<std::mutex> lock(mutex_);
    fd::SampleInfo info;
    while (reader_->take_next_sample(&scratch_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) {
        C::from_gen(scratch_, *static_cast<Plain*>(sample));
        if (out != nullptr) {
          const auto& g = info.sample_identity.writer_guid();
          std::memcpy(out->writer_guid.data(), g.guidPrefix.value, 12);
          std::memcpy(out->writer_guid.data() + 12, g.entityId.value, 4);
        }
        return true;
      }
    }
    return false;
  }

  bool wait_for_data(std::chrono::nanoseconds timeout) override {
    // Read the callback counter first so a sample arriving between the unread
    // check and the wait is not missed.
    std::uint64_t seq = listener_.data_seq();
    if (reader_->get_unread_count() > 0) return true;
    return listener_.wait_new_data(seq, timeout);
  }

  void set_on_data(std::function<void()> cb) override { listener_.set_on_data(std::move(cb)); }
  int matched_count() const override { return listener_.matched.load(); }
  LivelinessStatus liveliness() const override { return listener_.liveliness(); }
  void set_on_liveliness(std::function<void(const LivelinessStatus&)> cb) override {
    listener_.set_on_liveliness(std::move(cb));
  }

 private:
  std::shared_ptr<Core> core_;
  std::string topic_name_;
  fd::Topic* topic_ = nullptr;
  ReaderListener listener_;
  fd::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  typename C::Gen scratch_;
};

// ----------------------------------------------------------- participant ----

class FastParticipant final : public Participant {
 public:
  FastParticipant(int domain_id, const ParticipantOptions& options)
      : core_(std::make_shared<Core>(domain_id, options)) {}

  Vendor vendor() const override { return Vendor::FastDds; }
  int domain_id() const override { return core_->domain_id(); }

  std::unique_ptr<backend::WriterImpl> create_writer_impl(TopicType type, const std::string& topic,
                                                          QosProfile qos) override {
    switch (type) {
      case TopicType::VehicleState: return std::make_unique<FastWriter<msg::VehicleState>>(core_, topic, qos);
      case TopicType::Command: return std::make_unique<FastWriter<msg::Command>>(core_, topic, qos);
      case TopicType::Plan: return std::make_unique<FastWriter<msg::Plan>>(core_, topic, qos);
      case TopicType::SwarmState: return std::make_unique<FastWriter<msg::SwarmState>>(core_, topic, qos);
      case TopicType::AgentStatus: return std::make_unique<FastWriter<msg::AgentStatus>>(core_, topic, qos);
      case TopicType::TargetFix: return std::make_unique<FastWriter<msg::TargetFix>>(core_, topic, qos);
    }
    throw Error("fastdds: unknown topic type");
  }

  std::unique_ptr<backend::ReaderImpl> create_reader_impl(TopicType type, const std::string& topic,
                                                          QosProfile qos) override {
    switch (type) {
      case TopicType::VehicleState: return std::make_unique<FastReader<msg::VehicleState>>(core_, topic, qos);
      case TopicType::Command: return std::make_unique<FastReader<msg::Command>>(core_, topic, qos);
      case TopicType::Plan: return std::make_unique<FastReader<msg::Plan>>(core_, topic, qos);
      case TopicType::SwarmState: return std::make_unique<FastReader<msg::SwarmState>>(core_, topic, qos);
      case TopicType::AgentStatus: return std::make_unique<FastReader<msg::AgentStatus>>(core_, topic, qos);
      case TopicType::TargetFix: return std::make_unique<FastReader<msg::TargetFix>>(core_, topic, qos);
    }
    throw Error("fastdds: unknown topic type");
  }

 private:
  std::shared_ptr<Core> core_;
};

}  // namespace

std::unique_ptr<Participant> make_participant(int domain_id, const ParticipantOptions& options) {
  return std::make_unique<FastParticipant>(domain_id, options);
}

}  // namespace kairos::dds::fastdds
