// An MCAP file of kairos topics: one CDR channel per DDS topic (the names of
// dds/topics.hpp), created on first use, each with its own sequence counter;
// one omgidl schema per message type, registered on first use. The
// in-process run writes it directly; kairos-record (record/node) calls the
// same methods as samples arrive (log time = receive time, publish time =
// the sample's own time).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "kairos/dds/messages.hpp"
#include "kairos/dds/topics.hpp"
#include "kairos/mcap/kairos_cdr.hpp"
#include "kairos/mcap/writer.hpp"

namespace kairos::mcap {

class KairosRecording {
 public:
  KairosRecording(const std::string& path, WriterOptions options = {});

  // A sample of any kairos topic type T on the channel named `topic`.
  template <class T>
  void write(const std::string& topic, const T& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
    Chan& c = channel(topic, kSchemaName<T>);
    to_cdr(m, buf_);
    w_.write(c.id, c.seq++, log_ns, publish_ns, buf_);
  }

  // The channels of the in-process run, on the topics of dds/topics.hpp.
  void state(const dds::msg::VehicleState& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
    write(dds::topics::vehicle_state(m.id).name, m, log_ns, publish_ns);
  }
  void command(const dds::msg::Command& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
    write(dds::topics::vehicle_command(m.id).name, m, log_ns, publish_ns);
  }
  void plan(const dds::msg::Plan& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
    write(dds::topics::kPlan.name, m, log_ns, publish_ns);
  }
  void swarm(const dds::msg::SwarmState& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
    write(dds::topics::kSwarm.name, m, log_ns, publish_ns);
  }
  void status(const dds::msg::AgentStatus& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
    write(dds::topics::kStatus.name, m, log_ns, publish_ns);
  }

  void close() { w_.close(); }
  const McapWriter& writer() const { return w_; }
  // The underlying writer, for channels of other encodings beside the kairos ones.
  McapWriter& writer() { return w_; }

 private:
  struct Chan {
    ChannelId id;
    std::uint32_t seq = 0;
  };
  Chan& channel(const std::string& topic, std::string_view schema_name);

  McapWriter w_;
  std::unordered_map<std::string, SchemaId> schemas_;  // by schema name
  std::unordered_map<std::string, Chan> channels_;     // by topic
  std::vector<std::uint8_t> buf_;
};

}  // namespace kairos::mcap
