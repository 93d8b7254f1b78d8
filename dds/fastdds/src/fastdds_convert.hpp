// Plain kairos::dds::msg structs <-> fastddsgen-generated kairos::msg types.
// Private to the Fast DDS backend: the generated header never leaves it.
#pragma once

#include <algorithm>
#include <mutex>

#include "kairos/dds/dds.hpp"
#include "kairos/dds/messages.hpp"
#include "kairosPubSubTypes.h"  // fastddsgen output, in this backend's own binary dir

namespace kairos::dds::fastdds {

namespace gen = ::kairos::msg;
namespace plain = ::kairos::dds::msg;

// The generated TopicDataType::getKey() writes into a per-type scratch buffer
// (m_keyBuffer / m_md5), so it is not reentrant. It is called by write() on user
// threads and by the receive threads of the readers of the same participant:
// serialise it.
template <class PubSub>
class LockedPubSubType : public PubSub {
 public:
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    std::lock_guard<std::mutex> lock(key_mutex_);
    return PubSub::getKey(data, handle, force_md5);
  }

 private:
  std::mutex key_mutex_;
};

template <class Plain> struct Convert;

template <> struct Convert<plain::VehicleState> {
  using Gen = gen::VehicleState;
  using PubSub = gen::VehicleStatePubSubType;
  static constexpr TopicType type = TopicType::VehicleState;
  static void to_gen(const plain::VehicleState& s, Gen& g) {
    g.id(s.id);
    g.step(s.step);
    g.t_s(s.t_s);
    g.p_w(s.p_w);
    g.v_w(s.v_w);
    g.q_wb(s.q_wb);
    g.omega_b(s.omega_b);
    g.stamp_ns(s.stamp_ns);
  }
  static void from_gen(const Gen& g, plain::VehicleState& s) {
    s.id = g.id();
    s.step = g.step();
    s.t_s = g.t_s();
    s.p_w = g.p_w();
    s.v_w = g.v_w();
    s.q_wb = g.q_wb();
    s.omega_b = g.omega_b();
    s.stamp_ns = g.stamp_ns();
  }
};

template <> struct Convert<plain::Command> {
  using Gen = gen::Command;
  using PubSub = gen::CommandPubSubType;
  static constexpr TopicType type = TopicType::Command;
  static void to_gen(const plain::Command& s, Gen& g) {
    g.id(s.id);
    g.step(s.step);
    g.thrust_n(s.thrust_n);
    g.torque_b(s.torque_b);
    g.state_stamp_ns(s.state_stamp_ns);
    g.stamp_ns(s.stamp_ns);
  }
  static void from_gen(const Gen& g, plain::Command& s) {
    s.id = g.id();
    s.step = g.step();
    s.thrust_n = g.thrust_n();
    s.torque_b = g.torque_b();
    s.state_stamp_ns = g.state_stamp_ns();
    s.stamp_ns = g.stamp_ns();
  }
};

inline void phase_to_gen(const plain::Phase& s, gen::PlanPhase& g) {
  g.t_start_s(s.t_start_s);
  g.t_tbg_end_s(s.t_tbg_end_s);
  g.center_w(s.center_w);
  g.axis_a_w(s.axis_a_w);
  g.axis_b_w(s.axis_b_w);
  g.radius_m(s.radius_m);
  g.radius_rate_mps(s.radius_rate_mps);
  g.rate_radps(s.rate_radps);
  g.phase0_rad(s.phase0_rad);
  g.climb_mps(s.climb_mps);
  g.t_ref_s(s.t_ref_s);
  g.turns(s.turns);
  g.ramp_s(s.ramp_s);
}
inline void phase_from_gen(const gen::PlanPhase& g, plain::Phase& s) {
  s.t_start_s = g.t_start_s();
  s.t_tbg_end_s = g.t_tbg_end_s();
  s.center_w = g.center_w();
  s.axis_a_w = g.axis_a_w();
  s.axis_b_w = g.axis_b_w();
  s.radius_m = g.radius_m();
  s.radius_rate_mps = g.radius_rate_mps();
  s.rate_radps = g.rate_radps();
  s.phase0_rad = g.phase0_rad();
  s.climb_mps = g.climb_mps();
  s.t_ref_s = g.t_ref_s();
  s.turns = g.turns();
  s.ramp_s = g.ramp_s();
}

template <> struct Convert<plain::Plan> {
  using Gen = gen::Plan;
  using PubSub = gen::PlanPubSubType;
  static constexpr TopicType type = TopicType::Plan;
  static void to_gen(const plain::Plan& s, Gen& g) {
    g.vehicle_id(s.vehicle_id);
    g.plan_id(s.plan_id);
    g.n_vehicles(s.n_vehicles);
    g.target_w(s.target_w);
    g.t_b_s(s.t_b_s);
    g.contact_w(s.contact_w);
    g.yaw_ref_rad(s.yaw_ref_rad);
    g.n_phases(s.n_phases);
    for (std::size_t i = 0; i < plain::Plan::kMaxPhases; ++i) phase_to_gen(s.phases[i], g.phases()[i]);
  }
  static void from_gen(const Gen& g, plain::Plan& s) {
    s.vehicle_id = g.vehicle_id();
    s.plan_id = g.plan_id();
    s.n_vehicles = g.n_vehicles();
    s.target_w = g.target_w();
    s.t_b_s = g.t_b_s();
    s.contact_w = g.contact_w();
    s.yaw_ref_rad = g.yaw_ref_rad();
    s.n_phases = g.n_phases();
    for (std::size_t i = 0; i < plain::Plan::kMaxPhases; ++i) phase_from_gen(g.phases()[i], s.phases[i]);
  }
};

template <> struct Convert<plain::SwarmState> {
  using Gen = gen::SwarmState;
  using PubSub = gen::SwarmStatePubSubType;
  static constexpr TopicType type = TopicType::SwarmState;
  static void to_gen(const plain::SwarmState& s, Gen& g) {
    g.chunk(s.chunk);
    g.step(s.step);
    g.t_s(s.t_s);
    g.n_total(s.n_total);
    g.count(s.count);
    for (std::size_t i = 0; i < plain::SwarmState::kChunk; ++i) {
      const plain::SwarmVehicle& v = s.vehicles[i];
      gen::SwarmVehicle& gv = g.vehicles()[i];
      gv.id(v.id);
      gv.alive(v.alive);
      gv.p_w(v.p_w);
      gv.v_w(v.v_w);
      gv.q_wb(v.q_wb);
      gv.omega_b(v.omega_b);
    }
  }
  static void from_gen(const Gen& g, plain::SwarmState& s) {
    s.chunk = g.chunk();
    s.step = g.step();
    s.t_s = g.t_s();
    s.n_total = g.n_total();
    s.count = g.count();
    for (std::size_t i = 0; i < plain::SwarmState::kChunk; ++i) {
      const gen::SwarmVehicle& gv = g.vehicles()[i];
      plain::SwarmVehicle& v = s.vehicles[i];
      v.id = gv.id();
      v.alive = gv.alive();
      v.p_w = gv.p_w();
      v.v_w = gv.v_w();
      v.q_wb = gv.q_wb();
      v.omega_b = gv.omega_b();
    }
  }
};

template <> struct Convert<plain::AgentStatus> {
  using Gen = gen::AgentStatus;
  using PubSub = gen::AgentStatusPubSubType;
  static constexpr TopicType type = TopicType::AgentStatus;
  static void to_gen(const plain::AgentStatus& s, Gen& g) {
    g.id(s.id);
    g.phase(s.phase);
    g.step(s.step);
    g.health_flags(s.health_flags);
    g.note(s.note);
  }
  static void from_gen(const Gen& g, plain::AgentStatus& s) {
    s.id = g.id();
    s.phase = g.phase();
    s.step = g.step();
    s.health_flags = g.health_flags();
    s.note = g.note();
  }
};

}  // namespace kairos::dds::fastdds
