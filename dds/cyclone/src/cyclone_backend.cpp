// Cyclone DDS backend over the C API and the idlc-generated C types.
//
// Default configuration (only when the user did not set CYCLONEDDS_URI): each
// domain is created explicitly with dds_create_domain() and an inline XML that
//  - raises MaxAutoParticipantIndex (default 9) so that >= 64 participants fit on
//    one host even when Cyclone falls back to unicast discovery (no multicast-capable
//    interface, e.g. only `lo`),
//  - shortens the SPDP interval to 1 s so a participant that starts later (in
//    particular a Fast DDS one that Cyclone only learns about via unicast) is
//    discovered within about a second,
//  - leaves the interface choice to Cyclone (default interface), so the same
//    defaults work across machines and network namespaces,
//  - uses multicast for participant discovery (SPDP) only, and unicast for
//    everything else: with a second reader on a vehicle topic (kairos-record,
//    a monitor) Cyclone otherwise sends that topic's samples to the multicast
//    group, which every participant of the host has joined, so each agent
//    receives and drops every vehicle's states and commands (O(N^2) work;
//    bench/FINDINGS.md "Recording overhead"),
//  - enables iceoryx shared memory only with --transport shm (shm_config()),
//  - with KAIROS_DISCOVERY_INDEX/_PEERS (kairos run --discovery peers): a fixed
//    participant index, multicast off, SPDP to the listed peers only
//    (kairos/dds/discovery.hpp).
// With CYCLONEDDS_URI set, Cyclone reads the user's configuration unchanged.
#include <dds/dds.h>
#include <dds/ddsc/dds_loan_api.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "cyclone_convert.hpp"
#include "kairos/dds/backend.hpp"
#include "kairos/dds/discovery.hpp"
#include "kairos/dds/transport.hpp"

namespace kairos::dds::cyclone {
namespace {

std::string rc_str(dds_return_t rc) { return dds_strretcode(rc); }

[[noreturn]] void fail(const std::string& what, dds_return_t rc) {
  if (rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
    throw SecurityError("cyclone: " + what + ": not allowed by the permissions (DDS Security)");
  throw Error("cyclone: " + what + ": " + rc_str(rc));
}

// DDS Security through participant QoS properties (Cyclone's dds.sec.*
// names), with the plugins Debian installs beside libddsc.
#ifndef KAIROS_CYCLONE_SECURITY_DIR
#define KAIROS_CYCLONE_SECURITY_DIR ""
#endif
void set_security(dds_qos_t* q, const Security& s) {
  const std::string dir = KAIROS_CYCLONE_SECURITY_DIR;
  if (dir.empty()) throw SecurityError("cyclone: this build found no DDS Security plugins (libdds_security_auth.so)");
  struct Plugin {
    const char* kind;
    const char* lib;
    const char* init;
    const char* fini;
  };
  for (const Plugin& p : {Plugin{"auth", "libdds_security_auth.so", "init_authentication", "finalize_authentication"},
                          Plugin{"access", "libdds_security_ac.so", "init_access_control", "finalize_access_control"},
                          Plugin{"crypto", "libdds_security_crypto.so", "init_crypto", "finalize_crypto"}}) {
    const std::string base = std::string("dds.sec.") + p.kind + ".library.";
    dds_qset_prop(q, (base + "path").c_str(), (dir + "/" + p.lib).c_str());
    dds_qset_prop(q, (base + "init").c_str(), p.init);
    dds_qset_prop(q, (base + "finalize").c_str(), p.fini);
  }
  const auto file = [](const std::string& path) { return "file:" + path; };
  dds_qset_prop(q, "dds.sec.auth.identity_ca", file(s.identity_ca).c_str());
  dds_qset_prop(q, "dds.sec.auth.identity_certificate", file(s.identity_cert).c_str());
  dds_qset_prop(q, "dds.sec.auth.private_key", file(s.private_key).c_str());
  dds_qset_prop(q, "dds.sec.access.permissions_ca", file(s.permissions_ca).c_str());
  dds_qset_prop(q, "dds.sec.access.governance", file(s.governance).c_str());
  dds_qset_prop(q, "dds.sec.access.permissions", file(s.permissions).c_str());
}

dds_duration_t to_dds(std::chrono::nanoseconds d) {
  return d.count() <= 0 ? 0 : static_cast<dds_duration_t>(d.count());
}

// Per-TopicType vtable: descriptor + untyped conversion.
struct TypeOps {
  const dds_topic_descriptor_t* desc;
  std::size_t c_size;
  void (*to)(const void* plain, void* c);
  void (*from)(const void* c, void* plain);
};

template <class P, class C> TypeOps ops_for(const dds_topic_descriptor_t* d) {
  return TypeOps{d, sizeof(C),
                 [](const void* p, void* c) { to_c(*static_cast<const P*>(p), *static_cast<C*>(c)); },
                 [](const void* c, void* p) { from_c(*static_cast<const C*>(c), *static_cast<P*>(p)); }};
}

const TypeOps& ops(TopicType t) {
  static const TypeOps vs = ops_for<msg::VehicleState, kairos_msg_VehicleState>(&kairos_msg_VehicleState_desc);
  static const TypeOps cm = ops_for<msg::Command, kairos_msg_Command>(&kairos_msg_Command_desc);
  static const TypeOps pl = ops_for<msg::Plan, kairos_msg_Plan>(&kairos_msg_Plan_desc);
  static const TypeOps sw = ops_for<msg::SwarmState, kairos_msg_SwarmState>(&kairos_msg_SwarmState_desc);
  static const TypeOps st = ops_for<msg::AgentStatus, kairos_msg_AgentStatus>(&kairos_msg_AgentStatus_desc);
  static const TypeOps tf = ops_for<msg::TargetFix, kairos_msg_TargetFix>(&kairos_msg_TargetFix_desc);
  switch (t) {
    case TopicType::VehicleState: return vs;
    case TopicType::Command: return cm;
    case TopicType::Plan: return pl;
    case TopicType::SwarmState: return sw;
    case TopicType::AgentStatus: return st;
    case TopicType::TargetFix: return tf;
  }
  return vs;
}

// The largest generated struct, so one stack buffer fits every type.
union AnySample {
  kairos_msg_VehicleState a;
  kairos_msg_Command b;
  kairos_msg_Plan c;
  kairos_msg_SwarmState d;
  kairos_msg_AgentStatus e;
  kairos_msg_TargetFix f;
};

// ---- transport ----------------------------------------------------------
// --transport shm: the domain attaches to the host's RouDi, and the hot path
// (State, Command) uses iceoryx for peers on this host: Cyclone 0.10 accepts
// an endpoint on iceoryx when it is keep-last, volatile or transient-local,
// automatic liveliness, infinite deadline, of a fixed-size type (Status has
// manual liveliness: never). The Prefix names the domain's iceoryx services,
// so runs on other domains sharing the RouDi never see each other's samples.
std::string shm_config(int domain_id) {
  if (transport() != Transport::Shm) return "";
  return "<SharedMemory><Enable>true</Enable><Prefix>" + shm_service(domain_id) +
         "</Prefix><LogLevel>warn</LogLevel></SharedMemory>";
}

// Plan and Swarm stay on the network path. DDS reports a match before
// iceoryx has connected the subscriber (RouDi connects ports in its own
// loop), so a sample written once right after the match can be lost: the
// sim's initial swarm state was (the planner timed out at N = 16), while the
// sim re-sends an unanswered state and the agents answer every state. And
// iceoryx keeps a transient-local history per writer, not per instance: a
// late-joining agent got only the last vehicle's plan. Ignoring samples of the
// own participant makes an endpoint ineligible and changes nothing for kairos:
// no process both writes and reads plans or swarm states on one participant.
void keep_off_iceoryx(dds_qos_t* q) {
  if (transport() == Transport::Shm) dds_qset_ignorelocal(q, DDS_IGNORELOCAL_PARTICIPANT);
}

// ---- QoS ------------------------------------------------------------------
struct Qos {
  dds_qos_t* q;
  Qos(QosProfile p, bool writer) : q(dds_create_qos()) {
    QosSpec s = qos_spec(p);
    if (writer && !s.keep_all && s.writer_depth > s.depth) s.depth = s.writer_depth;
    dds_qset_reliability(q, s.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                         static_cast<dds_duration_t>(s.max_blocking_ns));
    dds_qset_durability(q, s.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
    if (s.keep_all) {
      dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
    } else {
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, s.depth);
    }
    if (s.transient_local && !s.keep_all)
      dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, s.depth, DDS_LENGTH_UNLIMITED,
                                  DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    dds_qset_liveliness(q, s.liveliness_manual ? DDS_LIVELINESS_MANUAL_BY_TOPIC : DDS_LIVELINESS_AUTOMATIC,
                        s.liveliness_lease_ns > 0 ? static_cast<dds_duration_t>(s.liveliness_lease_ns) : DDS_INFINITY);
    if (p == QosProfile::Plan || p == QosProfile::Swarm) keep_off_iceoryx(q);
  }
  ~Qos() { dds_delete_qos(q); }
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
};

// ---- domains ------------------------------------------------------------
// One explicitly created domain per domain id and process (when no
// CYCLONEDDS_URI), shared by the participants of that id; deleted with the last.
struct Domain {
  dds_entity_t handle = 0;
  ~Domain() {
    if (handle > 0) dds_delete(handle);
  }
};

// ---- discovery (kairos/dds/discovery.hpp) ----
struct DiscoveryXml {
  std::string allow_multicast;  // General/AllowMulticast
  std::string discovery;        // the Discovery element
};

// Multicast SPDP (default), or static: a fixed ParticipantIndex, multicast off
// and one Peer per listed participant at its own SPDP port (an address with a
// port is that one locator, without Cyclone's 0..MaxAutoParticipantIndex
// expansion).
DiscoveryXml discovery_xml(int domain_id) {
  const std::optional<StaticDiscovery> sd = static_discovery_from_env(domain_id);
  if (sd) require_index_free(domain_id, sd->index);
  if (!sd) {
    // Auto indices up to the highest whose ports fit (Cyclone probes 0..max).
    return {"spdp", "<Discovery><MaxAutoParticipantIndex>" + std::to_string(max_participant_index(domain_id)) +
                        "</MaxAutoParticipantIndex><SPDPInterval>1s</SPDPInterval></Discovery>"};
  }
  std::string peers;
  for (const DiscoveryPeer& p : sd->peers) {
    if (p.index == sd->index && p.address == "127.0.0.1") continue;  // itself
    peers += "<Peer address=\"" + p.address + ":" + std::to_string(discovery_port(domain_id, p.index)) + "\"/>";
  }
  return {"false", "<Discovery><ParticipantIndex>" + std::to_string(sd->index) + "</ParticipantIndex><Peers>" + peers +
                       "</Peers><SPDPInterval>1s</SPDPInterval></Discovery>"};
}

std::string default_config(int domain_id) {
  const DiscoveryXml disc = discovery_xml(domain_id);
  return "<CycloneDDS><Domain Id=\"any\">"
         "<General><Interfaces><NetworkInterface autodetermine=\"true\"/></Interfaces>"
         "<AllowMulticast>" + disc.allow_multicast + "</AllowMulticast></General>" + disc.discovery +
         // One receive thread per process instead of two or three: 64 agents
         // matched in 8.4-8.7 s instead of 10.4-10.6 s (bench/FINDINGS.md).
         "<Internal><MultipleReceiveThreads>false</MultipleReceiveThreads>"
         // A fixed 500 kB high-water mark of unacknowledged data per writer
         // instead of the adaptive one that starts at 30 kB: the state and
         // command writers keep dds::kRepairDepth samples for a reader behind
         // (a recorder), and at 30 kB their writes blocked for up to the
         // 100 ms max_blocking_time whenever that reader lagged (N = 16 real
         // time: every agent lost at step 0; bench/FINDINGS.md).
         "<Watermarks><WhcHigh>500kB</WhcHigh><WhcHighInit>500kB</WhcHighInit><WhcAdaptive>false</WhcAdaptive></Watermarks>"
         "</Internal>" +
         shm_config(domain_id) +
         "</Domain></CycloneDDS>";
}

std::shared_ptr<Domain> acquire_domain(int domain_id) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && *uri != '\0') return nullptr;  // the user's configuration rules
  static std::mutex mu;
  static std::map<int, std::weak_ptr<Domain>> domains;
  std::lock_guard<std::mutex> lock(mu);
  if (auto d = domains[domain_id].lock()) return d;
  if (transport() == Transport::Shm && !roudi_running())
    throw Error("cyclone: --transport shm needs iceoryx's RouDi and none is running (kairos run starts one; "
                "or start iox-roudi, or use --transport udp)");
  auto d = std::make_shared<Domain>();
  const std::string cfg = default_config(domain_id);
  d->handle = dds_create_domain(static_cast<dds_domainid_t>(domain_id), cfg.c_str());
  if (d->handle < 0) {
    const dds_return_t rc = d->handle;
    d->handle = 0;
    // Already created by someone else in this process (e.g. a plain
    // dds_create_participant): just use it.
    if (rc == DDS_RETCODE_PRECONDITION_NOT_MET) return nullptr;
    fail("dds_create_domain(" + std::to_string(domain_id) + ")", rc);
  }
  domains[domain_id] = d;
  return d;
}

struct Entity {
  dds_entity_t h = 0;
  ~Entity() {
    if (h > 0) dds_delete(h);
  }
};

// ---- writer -------------------------------------------------------------
class CycloneWriter final : public backend::WriterImpl {
 public:
  CycloneWriter(dds_entity_t pp, TopicType t, const std::string& topic, QosProfile p) : ops_(ops(t)) {
    topic_.h = dds_create_topic(pp, ops_.desc, topic.c_str(), nullptr, nullptr);
    if (topic_.h < 0) fail("dds_create_topic '" + topic + "' (" + type_name(t) + ")", topic_.h);
    Qos q(p, true);
    wr_.h = dds_create_writer(pp, topic_.h, q.q, nullptr);
    if (wr_.h < 0) fail("dds_create_writer on topic '" + topic + "'", wr_.h);
    topic_name_ = topic;
    loan_ = dds_is_loan_available(wr_.h);  // on iceoryx (--transport shm)
  }
  ~CycloneWriter() override {
    if (wr_.h > 0) dds_delete(wr_.h);
    wr_.h = 0;
  }
  void write(const void* sample) override {
    void* chunk = nullptr;
    if (loan_ && dds_loan_sample(wr_.h, &chunk) == DDS_RETCODE_OK) {
      // Converted straight into the iceoryx chunk, which dds_write publishes without a copy.
      ops_.to(sample, chunk);
      const dds_return_t rc = dds_write(wr_.h, chunk);
      if (rc != DDS_RETCODE_OK) fail("dds_write (loaned) on topic '" + topic_name_ + "'", rc);
      return;
    }
    AnySample c;
    ops_.to(sample, &c);
    const dds_return_t rc = dds_write(wr_.h, &c);
    if (rc != DDS_RETCODE_OK) fail("dds_write on topic '" + topic_name_ + "'", rc);
  }
  int matched_count() const override {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(wr_.h, &st) != DDS_RETCODE_OK) return 0;
    return static_cast<int>(st.current_count);
  }
  bool wait_for_acks(std::chrono::nanoseconds timeout) override {
    return dds_wait_for_acks(wr_.h, to_dds(timeout)) == DDS_RETCODE_OK;
  }
  bool assert_liveliness() override { return dds_assert_liveliness(wr_.h) == DDS_RETCODE_OK; }

 private:
  const TypeOps& ops_;
  Entity topic_;  // declared first: deleted after the writer
  Entity wr_;
  std::string topic_name_;
  bool loan_ = false;
};

// ---- reader -------------------------------------------------------------
struct Callbacks {
  std::mutex mu;
  std::function<void()> on_data;
  std::function<void(const LivelinessStatus&)> on_liveliness;
};

void data_available_cb(dds_entity_t, void* arg) {
  auto* cb = static_cast<Callbacks*>(arg);
  std::function<void()> f;
  {
    std::lock_guard<std::mutex> lock(cb->mu);
    f = cb->on_data;
  }
  if (f) f();
}

void liveliness_cb(dds_entity_t, const dds_liveliness_changed_status_t st, void* arg) {
  auto* cb = static_cast<Callbacks*>(arg);
  std::function<void(const LivelinessStatus&)> f;
  {
    std::lock_guard<std::mutex> lock(cb->mu);
    f = cb->on_liveliness;
  }
  if (f) {
    LivelinessStatus s{static_cast<int>(st.alive_count), static_cast<int>(st.not_alive_count), st.alive_count_change,
                       st.not_alive_count_change};
    f(s);
  }
}

class CycloneReader final : public backend::ReaderImpl {
 public:
  CycloneReader(dds_entity_t pp, TopicType t, const std::string& topic, QosProfile p)
      : ops_(ops(t)), cbs_(std::make_unique<Callbacks>()) {
    topic_.h = dds_create_topic(pp, ops_.desc, topic.c_str(), nullptr, nullptr);
    if (topic_.h < 0) fail("dds_create_topic '" + topic + "' (" + type_name(t) + ")", topic_.h);
    Qos q(p, false);
    dds_listener_t* l = dds_create_listener(cbs_.get());
    dds_lset_data_available(l, data_available_cb);
    dds_lset_liveliness_changed(l, liveliness_cb);
    rd_.h = dds_create_reader(pp, topic_.h, q.q, l);
    dds_delete_listener(l);
    if (rd_.h < 0) fail("dds_create_reader on topic '" + topic + "'", rd_.h);
    ws_.h = dds_create_waitset(pp);
    if (ws_.h < 0) fail("dds_create_waitset", ws_.h);
    cond_.h = dds_create_readcondition(rd_.h, DDS_ANY_STATE);
    if (cond_.h < 0) fail("dds_create_readcondition", cond_.h);
    const dds_return_t rc = dds_waitset_attach(ws_.h, cond_.h, 0);
    if (rc != DDS_RETCODE_OK) fail("dds_waitset_attach", rc);
  }
  ~CycloneReader() override {
    // Waitset and condition first, then the reader (waits for running listeners), then the topic.
    if (ws_.h > 0) dds_delete(ws_.h);
    ws_.h = 0;
    if (cond_.h > 0) dds_delete(cond_.h);
    cond_.h = 0;
    if (rd_.h > 0) dds_delete(rd_.h);
    rd_.h = 0;
  }
  bool take_one(void* sample, SampleInfo* out) override {
    AnySample c;
    void* buf = &c;
    dds_sample_info_t info;
    while (true) {
      const dds_return_t n = dds_take(rd_.h, &buf, &info, 1, 1);
      if (n < 0) fail("dds_take", n);
      if (n == 0) return false;
      if (info.valid_data) {
        ops_.from(&c, sample);
        if (out != nullptr) *out = writer_of(info.publication_handle);
        return true;
      }
    }
  }
  // The sample info has the writer's local instance handle only; its GUID
  // is in the matched publication's built-in data, looked up once per writer.
  SampleInfo writer_of(dds_instance_handle_t h) {
    std::lock_guard<std::mutex> lock(guid_mu_);
    auto it = guids_.find(h);
    if (it != guids_.end()) return it->second;
    SampleInfo si;
    dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(rd_.h, h);
    if (ep == nullptr) return si;  // not known (yet): not cached, asked again on the next sample
    std::memcpy(si.writer_guid.data(), ep->key.v, 16);
    dds_builtintopic_free_endpoint(ep);
    guids_.emplace(h, si);
    return si;
  }
  bool wait_for_data(std::chrono::nanoseconds timeout) override {
    const dds_return_t n = dds_waitset_wait(ws_.h, nullptr, 0, to_dds(timeout));
    if (n < 0) fail("dds_waitset_wait", n);
    return n > 0;
  }
  void set_on_data(std::function<void()> cb) override {
    std::lock_guard<std::mutex> lock(cbs_->mu);
    cbs_->on_data = std::move(cb);
  }
  int matched_count() const override {
    dds_subscription_matched_status_t st{};
    if (dds_get_subscription_matched_status(rd_.h, &st) != DDS_RETCODE_OK) return 0;
    return static_cast<int>(st.current_count);
  }
  LivelinessStatus liveliness() const override {
    dds_liveliness_changed_status_t st{};
    if (dds_get_liveliness_changed_status(rd_.h, &st) != DDS_RETCODE_OK) return {};
    return LivelinessStatus{static_cast<int>(st.alive_count), static_cast<int>(st.not_alive_count), 0, 0};
  }
  void set_on_liveliness(std::function<void(const LivelinessStatus&)> cb) override {
    std::lock_guard<std::mutex> lock(cbs_->mu);
    cbs_->on_liveliness = std::move(cb);
  }

 private:
  const TypeOps& ops_;
  std::unique_ptr<Callbacks> cbs_;  // outlives the reader entity (deleted in the dtor body)
  Entity topic_;
  Entity rd_;
  Entity ws_;
  Entity cond_;
  std::mutex guid_mu_;
  std::map<dds_instance_handle_t, SampleInfo> guids_;  // writer handle -> GUID
};

// ---- participant --------------------------------------------------------
class CycloneParticipant final : public Participant {
 public:
  CycloneParticipant(int domain_id, const ParticipantOptions& o) : domain_id_(domain_id) {
    domain_ = acquire_domain(domain_id);
    dds_qos_t* q = dds_create_qos();
    dds_qset_entity_name(q, o.name.c_str());
    if (o.security.enabled()) set_security(q, o.security);
    pp_.h = dds_create_participant(static_cast<dds_domainid_t>(domain_id), q, nullptr);
    dds_delete_qos(q);
    if (pp_.h < 0 && o.security.enabled())
      throw SecurityError("cyclone: dds_create_participant(domain " + std::to_string(domain_id) +
                          ") refused the DDS Security files (" + o.security.identity_cert + ", " +
                          o.security.permissions + "): " + rc_str(pp_.h));
    if (pp_.h < 0)
      fail("dds_create_participant(domain " + std::to_string(domain_id) + ")" +
               (std::getenv("CYCLONEDDS_URI") ? " with CYCLONEDDS_URI" : ""),
           pp_.h);
  }
  ~CycloneParticipant() override {
    if (pp_.h > 0) dds_delete(pp_.h);
    pp_.h = 0;
    domain_.reset();
  }
  Vendor vendor() const override { return Vendor::Cyclone; }
  int domain_id() const override { return domain_id_; }
  std::unique_ptr<backend::WriterImpl> create_writer_impl(TopicType t, const std::string& topic,
                                                          QosProfile q) override {
    return std::make_unique<CycloneWriter>(pp_.h, t, topic, q);
  }
  std::unique_ptr<backend::ReaderImpl> create_reader_impl(TopicType t, const std::string& topic,
                                                          QosProfile q) override {
    return std::make_unique<CycloneReader>(pp_.h, t, topic, q);
  }

 private:
  int domain_id_;
  std::shared_ptr<Domain> domain_;
  Entity pp_;
};

}  // namespace

std::unique_ptr<Participant> make_participant(int domain_id, const ParticipantOptions& options) {
  return std::make_unique<CycloneParticipant>(domain_id, options);
}

}  // namespace kairos::dds::cyclone
