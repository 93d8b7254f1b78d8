// The readers of a passive participant (kairos-record, kairos-foxglove): one
// per kairos topic of dds/topics.hpp, the swarm-wide ones at construction and
// each vehicle's on add_vehicles_below(). Every sample is handed to an inbox
// on the middleware thread that delivered it.
//
//   struct MyInbox { template <class T> void push(const std::string* topic, const T& m); };
//   MyInbox in;
//   passive::Subscriptions<MyInbox> subs(*participant, in, my_qos);  // my_qos: topic QoS -> reader QoS
//   subs.add_vehicles_below(16);
//
// Inbox::push runs on middleware threads (it must lock what it shares); its
// `topic` points at the topic's name, which lives as long as the
// Subscriptions. The QoS function maps each topic's profile onto the
// reader's (passive::topic_qos, the default: the topic's own).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "kairos/dds/dds.hpp"
#include "kairos/dds/topics.hpp"

namespace kairos::passive {

inline dds::QosProfile topic_qos(dds::QosProfile q) { return q; }

template <class Inbox>
class Subscriptions {
 public:
  using ReaderQos = dds::QosProfile (*)(dds::QosProfile);

  Subscriptions(dds::Participant& p, Inbox& in, ReaderQos qos = topic_qos) : p_(p), in_(in), qos_(qos) {
    dds::topics::for_each_swarm_topic([this](const auto& t) { add(t); });
  }
  ~Subscriptions() { detach(); }
  Subscriptions(const Subscriptions&) = delete;
  Subscriptions& operator=(const Subscriptions&) = delete;

  /// Subscribes the vehicle topics of every id below n not subscribed yet.
  void add_vehicles_below(std::uint32_t n) {
    for (; vehicles_ < n; ++vehicles_) dds::topics::for_each_vehicle_topic(vehicles_, [this](const auto& t) { add(t); });
  }
  /// Vehicle ids 0..vehicles()-1 are subscribed.
  std::uint32_t vehicles() const { return vehicles_; }
  /// Readers in all.
  std::size_t count() const { return subs_.size(); }
  /// Removes every reader's callback: no sample reaches the inbox from a
  /// middleware thread after this.
  void detach() {
    for (auto& s : subs_) s->detach();
  }
  /// Hands what the readers hold to the inbox on the caller's thread (after
  /// detach(): what arrived since the last callback).
  void take_all() {
    for (auto& s : subs_) s->take_all();
  }

 private:
  struct SubBase {
    virtual ~SubBase() = default;
    virtual void take_all() = 0;
    virtual void detach() = 0;
  };
  template <class T>
  struct Sub final : SubBase {
    Sub(std::string t, Inbox& in) : topic(std::move(t)), inbox(in) {}
    void take_all() override {
      while (auto s = reader.take_one()) inbox.push(&topic, *s);
    }
    void detach() override { reader.on_data({}); }
    std::string topic;  // stable address: the inbox keeps pointers to it
    Inbox& inbox;
    dds::Reader<T> reader;
  };

  template <class T>
  void add(const dds::Topic<T>& t) {
    auto s = std::make_unique<Sub<T>>(t.name, in_);
    s->reader = p_.create_reader<T>(t.name, qos_(t.qos));
    Sub<T>* raw = s.get();
    s->reader.on_data([raw] { raw->take_all(); });
    subs_.push_back(std::move(s));
    raw->take_all();  // what arrived before the callback was set (transient-local history)
  }

  dds::Participant& p_;
  Inbox& in_;
  ReaderQos qos_;
  std::vector<std::unique_ptr<SubBase>> subs_;
  std::uint32_t vehicles_ = 0;
};

}  // namespace kairos::passive
