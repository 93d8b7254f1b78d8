// kairos vendor-neutral DDS API (in the spirit of ROS 2's rmw).
//
//   Vendor v = kairos::dds::resolve_vendor(cli_dds);          // --dds, else KAIROS_DDS, else cyclone
//   auto p   = kairos::dds::make_participant(v, domain, {});
//   auto w   = p->create_writer<msg::VehicleState>("kairos/vehicle/0/state", QosProfile::State);
//   auto r   = p->create_reader<msg::Command>("kairos/vehicle/0/command", QosProfile::Command);
//   w.write(state);  if (r.wait_for_data(1ms)) while (auto c = r.take_one()) ...
//
// Threading: Writer/Reader methods may be called from any thread; on_data and
// on_liveliness callbacks run on a middleware thread and must be short and
// must not destroy the reader they belong to.
// Lifetime: destroy writers and readers before their participant.
// Every blocking call takes a timeout; none blocks forever.
// Errors: middleware failures throw kairos::dds::Error with a one-line message.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "kairos/dds/messages.hpp"

namespace kairos::dds {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Vendor { Cyclone, FastDds };

// "cyclone" / "fastdds".
const char* to_string(Vendor v);
// Accepts "cyclone", "cyclonedds", "fastdds", "fastrtps", "fast-dds" (case-insensitive).
std::optional<Vendor> parse_vendor(std::string_view name);
// Vendors compiled into this executable, in a fixed order (cyclone first).
std::vector<Vendor> available_vendors();
// cli_value if non-empty, else env KAIROS_DDS if set and non-empty, else cyclone.
// Throws Error("unknown DDS vendor 'foo': available: cyclone, fastdds (use --dds or KAIROS_DDS)")
// for an unknown name or a vendor that is not built.
Vendor resolve_vendor(const std::string& cli_value);

// Named QoS profiles (identical on both vendors; see qos_spec()).
//  State   : reliable, keep-last 1, volatile.       sim -> agent, newest state only.
//  Command : reliable, keep-last 1, volatile.       agent -> sim, newest command only.
//            Their writers keep the last kRepairDepth samples (readers still 1):
//            a reader that lost samples (a recorder starved of CPU, its socket
//            full) gets them repaired instead of skipped. A reader delivers in
//            order either way (a lost sample costs one NACK round trip whether
//            the writer answers with the sample or with a gap), so a keep-last 1
//            reader waits no longer for the newest.
//  Plan    : reliable, transient-local, keep-last 1 per instance (key vehicle_id):
//            a late-joining reader receives every vehicle's current plan.
//  Swarm   : best effort, keep-last 1, volatile.    monitoring, loss tolerated.
//  Status  : reliable, keep-last 1, transient-local, liveliness MANUAL_BY_TOPIC
//            with a 400 ms lease: the writer asserts it (Writer::assert_liveliness,
//            every kStatusAssertPeriod, or any write), so a dead (even SIGKILLed)
//            or stopped writer is reported not alive in < 1 s. Manual, not
//            AUTOMATIC: automatic liveliness is asserted per participant to every
//            participant of the domain (reliable, multicast, acknowledged by all),
//            O(N^2) messages per lease for N processes, which at N = 64 cost more
//            than the control traffic; a manual assertion goes to this writer's
//            readers only (the sim). bench/FINDINGS.md "Liveliness" has the numbers.
//  Stream  : reliable, keep-all, volatile (writer blocks, bounded by a 10 s
//            max_blocking_time, when the reader's resources are full). For lossless
//            sequences (logs, bulk transfers, the conformance suite's 10 000 samples).
enum class QosProfile { State, Command, Plan, Swarm, Status, Stream };
// How often a Status writer must assert its liveliness (lease 400 ms: a quarter,
// so one late wake-up of the asserting thread does not read as a death).
constexpr std::chrono::milliseconds kStatusAssertPeriod{100};
const char* to_string(QosProfile q);

// Vendor-neutral description of a profile; backends map this 1:1 onto their QoS.
struct QosSpec {
  bool reliable = true;
  bool transient_local = false;
  bool keep_all = false;          // else keep-last `depth`
  int depth = 1;
  std::int64_t liveliness_lease_ns = 0;  // 0: infinite lease
  bool liveliness_manual = false;         // MANUAL_BY_TOPIC (writer asserts), else AUTOMATIC
  std::int64_t max_blocking_ns = 100'000'000;  // reliable writer max blocking time
  int writer_depth = 0;           // keep-last: a writer keeps max(depth, writer_depth) samples per instance
};
// State and Command writers' history: 1 s at the 1 kHz step.
constexpr int kRepairDepth = 1000;
QosSpec qos_spec(QosProfile q);

// The message types that can be topics.
enum class TopicType { VehicleState, Command, Plan, SwarmState, AgentStatus, TargetFix };
// Registered type name, identical on both vendors: "kairos::msg::VehicleState", ...
const char* type_name(TopicType t);
// Short CLI names: state, command, plan, swarm, status.
const char* short_name(TopicType t);
std::optional<TopicType> parse_topic_type(std::string_view short_name);

template <class T> struct TopicTraits;
template <> struct TopicTraits<msg::VehicleState> { static constexpr TopicType type = TopicType::VehicleState; };
template <> struct TopicTraits<msg::Command> { static constexpr TopicType type = TopicType::Command; };
template <> struct TopicTraits<msg::Plan> { static constexpr TopicType type = TopicType::Plan; };
template <> struct TopicTraits<msg::SwarmState> { static constexpr TopicType type = TopicType::SwarmState; };
template <> struct TopicTraits<msg::AgentStatus> { static constexpr TopicType type = TopicType::AgentStatus; };
template <> struct TopicTraits<msg::TargetFix> { static constexpr TopicType type = TopicType::TargetFix; };

// OMG DDS-Security 1.1 files of one participant (absolute paths; PEM and
// S/MIME as `kairos security init` writes them). Empty identity_cert: plain
// (no security). Each backend maps these onto its builtin plugins
// (authentication PKI-DH, access control Permissions, AES-GCM-GMAC crypto).
struct Security {
  std::string identity_ca;     // PEM certificate of the identity CA
  std::string identity_cert;   // PEM certificate of this participant
  std::string private_key;     // PEM private key of this participant
  std::string permissions_ca;  // PEM certificate of the permissions CA
  std::string governance;      // S/MIME-signed governance document
  std::string permissions;     // S/MIME-signed permissions document
  bool enabled() const { return !identity_cert.empty(); }
};

// A failure that security caused (a handshake plugin refused the files, access
// control refused an endpoint): a configuration problem, not a middleware fault.
class SecurityError : public Error {
 public:
  using Error::Error;
};

struct ParticipantOptions {
  std::string name = "kairos";  // participant name (shown by vendor tools where supported)
  Security security;            // disabled by default
};

// Liveliness of the writers matched by a reader.
struct LivelinessStatus {
  int alive_count = 0;             // matched writers currently alive
  int not_alive_count = 0;         // matched writers whose liveliness was lost
  int alive_count_change = 0;      // since the previous callback
  int not_alive_count_change = 0;
};

// Who wrote a sample: the writer's RTPS GUID (16 bytes, the same on both
// vendors; the first 12 bytes, the GUID prefix, name the writer's participant).
struct SampleInfo {
  std::array<std::uint8_t, 16> writer_guid{};  ///< all zero: not known
  bool known() const {
    for (std::uint8_t b : writer_guid)
      if (b) return true;
    return false;
  }
  /// True when both writers belong to the same participant (equal GUID prefixes).
  bool same_participant(const SampleInfo& o) const {
    for (int i = 0; i < 12; ++i)
      if (writer_guid[i] != o.writer_guid[i]) return false;
    return known() && o.known();
  }
};

namespace backend {

// Untyped writer over a plain struct: `sample` points at the msg:: struct of
// the TopicType the writer was created for.
class WriterImpl {
 public:
  virtual ~WriterImpl() = default;
  virtual void write(const void* sample) = 0;  // throws Error
  virtual int matched_count() const = 0;       // matched readers
  // Blocks until every matched reliable reader acknowledged all samples
  // written so far; false on timeout.
  virtual bool wait_for_acks(std::chrono::nanoseconds timeout) = 0;
  // Asserts this writer's liveliness; for the MANUAL_BY_TOPIC profile (Status)
  // only. False when the vendor refused the assertion (Fast DDS 2.9 does so at
  // times on a loaded host, bench/FINDINGS.md): the caller retries at its next
  // period; a lapse is then judged by the readers' lease, as for any silence.
  virtual bool assert_liveliness() = 0;
};

class ReaderImpl {
 public:
  virtual ~ReaderImpl() = default;
  // Take one valid sample into *sample (a msg:: struct) and, when info is not
  // null, its writer into *info. Returns false when none is left. Samples
  // without data (dispose/unregister) are consumed silently.
  virtual bool take_one(void* sample, SampleInfo* info) = 0;
  // True when samples may be available (spurious true allowed), false on timeout.
  virtual bool wait_for_data(std::chrono::nanoseconds timeout) = 0;
  // Called on a middleware thread when data arrives; empty function removes it.
  virtual void set_on_data(std::function<void()> cb) = 0;
  virtual int matched_count() const = 0;       // matched writers
  virtual LivelinessStatus liveliness() const = 0;
  virtual void set_on_liveliness(std::function<void(const LivelinessStatus&)> cb) = 0;
};

}  // namespace backend

// Poll-with-timeout helper used for wait_for_matched (2 ms steps).
bool wait_until(const std::function<bool()>& pred, std::chrono::nanoseconds timeout);

template <class T>
class Writer {
 public:
  Writer() = default;
  explicit Writer(std::unique_ptr<backend::WriterImpl> impl) : impl_(std::move(impl)) {}
  void write(const T& sample) { impl_->write(&sample); }
  int matched_count() const { return impl_->matched_count(); }
  bool wait_for_matched(int n, std::chrono::nanoseconds timeout) const {
    return wait_until([&] { return impl_->matched_count() >= n; }, timeout);
  }
  bool wait_for_acks(std::chrono::nanoseconds timeout) { return impl_->wait_for_acks(timeout); }
  bool assert_liveliness() { return impl_->assert_liveliness(); }
  explicit operator bool() const { return impl_ != nullptr; }

 private:
  std::unique_ptr<backend::WriterImpl> impl_;
};

template <class T>
class Reader {
 public:
  Reader() = default;
  explicit Reader(std::unique_ptr<backend::ReaderImpl> impl) : impl_(std::move(impl)) {}
  // Appends every available sample to out; returns how many were appended.
  std::size_t take(std::vector<T>& out) {
    std::size_t n = 0;
    T s;
    while (impl_->take_one(&s, nullptr)) { out.push_back(s); ++n; }
    return n;
  }
  std::optional<T> take_one() {
    T s;
    if (impl_->take_one(&s, nullptr)) return s;
    return std::nullopt;
  }
  // The same, with the sample's writer in info.
  std::optional<T> take_one(SampleInfo& info) {
    T s;
    if (impl_->take_one(&s, &info)) return s;
    return std::nullopt;
  }
  bool wait_for_data(std::chrono::nanoseconds timeout) { return impl_->wait_for_data(timeout); }
  void on_data(std::function<void()> cb) { impl_->set_on_data(std::move(cb)); }
  int matched_count() const { return impl_->matched_count(); }
  bool wait_for_matched(int n, std::chrono::nanoseconds timeout) const {
    return wait_until([&] { return impl_->matched_count() >= n; }, timeout);
  }
  LivelinessStatus liveliness() const { return impl_->liveliness(); }
  int alive_writers() const { return impl_->liveliness().alive_count; }
  void on_liveliness(std::function<void(const LivelinessStatus&)> cb) { impl_->set_on_liveliness(std::move(cb)); }
  explicit operator bool() const { return impl_ != nullptr; }

 private:
  std::unique_ptr<backend::ReaderImpl> impl_;
};

class Participant {
 public:
  virtual ~Participant() = default;
  Participant() = default;
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  virtual Vendor vendor() const = 0;
  virtual int domain_id() const = 0;

  template <class T>
  Writer<T> create_writer(const std::string& topic, QosProfile qos) {
    return Writer<T>(create_writer_impl(TopicTraits<T>::type, topic, qos));
  }
  template <class T>
  Reader<T> create_reader(const std::string& topic, QosProfile qos) {
    return Reader<T>(create_reader_impl(TopicTraits<T>::type, topic, qos));
  }

  // Backend interface (throw Error on failure, never return null).
  virtual std::unique_ptr<backend::WriterImpl> create_writer_impl(TopicType type, const std::string& topic,
                                                                  QosProfile qos) = 0;
  virtual std::unique_ptr<backend::ReaderImpl> create_reader_impl(TopicType type, const std::string& topic,
                                                                  QosProfile qos) = 0;
};

constexpr int kMaxDomainId = 232;
// Throws Error("invalid DDS domain id N: must be 0..232") when out of range.
void validate_domain_id(int domain_id);

// Creates a participant of the given vendor. Throws Error when the vendor is
// not built, the domain id is invalid or the middleware fails.
std::unique_ptr<Participant> make_participant(Vendor vendor, int domain_id, const ParticipantOptions& options = {});

// CLOCK_MONOTONIC now [ns] (the clock of the *_stamp_ns fields).
std::int64_t monotonic_ns();

}  // namespace kairos::dds
