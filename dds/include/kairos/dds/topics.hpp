// Every kairos topic, declared once: its name, its message type and its QoS
// profile. Nodes, tools and tests create endpoints only through these, so a
// topic's name or QoS cannot differ between the process that writes it and
// the one that reads it.
//
//   auto w = topics::vehicle_state(3).writer(*participant);   // kairos/vehicle/3/state, State
//   auto r = topics::kPlan.reader(*participant);              // kairos/plan, Plan
#pragma once

#include <cstdint>
#include <string>

#include "kairos/dds/dds.hpp"

namespace kairos::dds {

// A topic: a name, the message type T carried on it and its QoS profile.
template <class T>
struct Topic {
  using Message = T;
  std::string name;
  QosProfile qos;

  Writer<T> writer(Participant& p) const { return p.create_writer<T>(name, qos); }
  Reader<T> reader(Participant& p) const { return p.create_reader<T>(name, qos); }
};

namespace topics {

// planner -> agents (and the sim, which records what was flown)
inline const Topic<msg::Plan> kPlan{"kairos/plan", QosProfile::Plan};
// sim -> planner, monitors: true states, low rate, chunks of 32 vehicles
inline const Topic<msg::SwarmState> kSwarm{"kairos/swarm", QosProfile::Swarm};
// agents -> sim, planner, launcher: phase, health, liveliness
inline const Topic<msg::AgentStatus> kStatus{"kairos/status", QosProfile::Status};
// sim -> planner: the catch target's noisy fixes, every one in order (the
// planner folds each into its estimate, as the in-process run does)
inline const Topic<msg::TargetFix> kTarget{"kairos/target", QosProfile::Stream};

// Per-vehicle prefix "kairos/vehicle/<id>", so each agent's traffic stays O(1) in N.
inline std::string vehicle_prefix(std::uint32_t id) { return "kairos/vehicle/" + std::to_string(id); }
// sim -> agent <id>: the measured state of step k
inline Topic<msg::VehicleState> vehicle_state(std::uint32_t id) {
  return {vehicle_prefix(id) + "/state", QosProfile::State};
}
// agent <id> -> sim: the command answering step k
inline Topic<msg::Command> vehicle_command(std::uint32_t id) {
  return {vehicle_prefix(id) + "/command", QosProfile::Command};
}

// Every topic, in two groups: the swarm-wide ones and each vehicle's; f is
// called with each Topic<T>. The one list passive readers (kairos-record,
// kairos-foxglove) subscribe, to extend with each new topic above.
template <class F>
void for_each_swarm_topic(F&& f) {
  f(kPlan);
  f(kSwarm);
  f(kStatus);
  f(kTarget);
}
template <class F>
void for_each_vehicle_topic(std::uint32_t id, F&& f) {
  f(vehicle_state(id));
  f(vehicle_command(id));
}

}  // namespace topics
}  // namespace kairos::dds
