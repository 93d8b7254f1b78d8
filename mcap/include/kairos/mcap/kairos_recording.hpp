// An MCAP file of kairos topics: one CDR channel per DDS topic (the names of
// dds/topics.hpp), created on first use, each with its own sequence counter.
// The in-process run writes it directly; a DDS recorder would call the same
// methods as samples arrive (log time = receive time, publish time = the
// sample's own time).
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "kairos/dds/messages.hpp"
#include "kairos/mcap/writer.hpp"

namespace kairos::mcap {

class KairosRecording {
 public:
  KairosRecording(const std::string& path, WriterOptions options = {});

  void state(const dds::msg::VehicleState& m, std::uint64_t log_ns, std::uint64_t publish_ns);
  void command(const dds::msg::Command& m, std::uint64_t log_ns, std::uint64_t publish_ns);
  void plan(const dds::msg::Plan& m, std::uint64_t log_ns, std::uint64_t publish_ns);
  void swarm(const dds::msg::SwarmState& m, std::uint64_t log_ns, std::uint64_t publish_ns);
  void status(const dds::msg::AgentStatus& m, std::uint64_t log_ns, std::uint64_t publish_ns);

  void close() { w_.close(); }
  const McapWriter& writer() const { return w_; }

 private:
  struct Chan {
    ChannelId id;
    std::uint32_t seq = 0;
  };
  template <class T>
  void put(Chan& c, const T& m, std::uint64_t log_ns, std::uint64_t publish_ns);

  McapWriter w_;
  SchemaId s_state_, s_command_, s_plan_, s_swarm_, s_status_;
  std::unordered_map<std::uint32_t, Chan> states_, commands_;
  Chan plan_, swarm_, status_;
  std::vector<std::uint8_t> buf_;
};

}  // namespace kairos::mcap
