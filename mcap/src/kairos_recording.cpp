#include "kairos/mcap/kairos_recording.hpp"

#include "kairos/dds/topics.hpp"
#include "kairos/mcap/kairos_cdr.hpp"

namespace kairos::mcap {

namespace topics = dds::topics;

KairosRecording::KairosRecording(const std::string& path, WriterOptions options)
    : w_(path, std::move(options)),
      s_state_(add_kairos_schema<dds::msg::VehicleState>(w_)),
      s_command_(add_kairos_schema<dds::msg::Command>(w_)),
      s_plan_(add_kairos_schema<dds::msg::Plan>(w_)),
      s_swarm_(add_kairos_schema<dds::msg::SwarmState>(w_)),
      s_status_(add_kairos_schema<dds::msg::AgentStatus>(w_)),
      plan_{w_.add_channel(topics::kPlan.name, kCdrEncoding, s_plan_)},
      swarm_{w_.add_channel(topics::kSwarm.name, kCdrEncoding, s_swarm_)},
      status_{w_.add_channel(topics::kStatus.name, kCdrEncoding, s_status_)} {}

template <class T>
void KairosRecording::put(Chan& c, const T& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
  to_cdr(m, buf_);
  w_.write(c.id, c.seq++, log_ns, publish_ns, buf_);
}

void KairosRecording::state(const dds::msg::VehicleState& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
  auto it = states_.find(m.id);
  if (it == states_.end())
    it = states_.emplace(m.id, Chan{w_.add_channel(topics::vehicle_state(m.id).name, kCdrEncoding, s_state_)}).first;
  put(it->second, m, log_ns, publish_ns);
}
void KairosRecording::command(const dds::msg::Command& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
  auto it = commands_.find(m.id);
  if (it == commands_.end())
    it = commands_.emplace(m.id, Chan{w_.add_channel(topics::vehicle_command(m.id).name, kCdrEncoding, s_command_)})
             .first;
  put(it->second, m, log_ns, publish_ns);
}
void KairosRecording::plan(const dds::msg::Plan& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
  put(plan_, m, log_ns, publish_ns);
}
void KairosRecording::swarm(const dds::msg::SwarmState& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
  put(swarm_, m, log_ns, publish_ns);
}
void KairosRecording::status(const dds::msg::AgentStatus& m, std::uint64_t log_ns, std::uint64_t publish_ns) {
  put(status_, m, log_ns, publish_ns);
}

}  // namespace kairos::mcap
