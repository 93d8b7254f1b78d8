// Plain C++ mirrors of the wire types in idl/kairos.idl (module kairos::msg).
// Units and frames are documented in the IDL; the field names are the same.
// Generated vendor types never leave a backend: nodes use only these structs.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace kairos::dds::msg {

struct VehicleState {
  std::uint32_t id = 0;             // key
  std::uint64_t step = 0;
  double t_s = 0.0;                 // [s]
  std::array<double, 3> p_w{};      // world ENU [m]
  std::array<double, 3> v_w{};      // world ENU [m/s]
  std::array<double, 4> q_wb{1.0, 0.0, 0.0, 0.0};  // w,x,y,z body->world
  std::array<double, 3> omega_b{};  // body FLU [rad/s]
  std::int64_t stamp_ns = 0;        // sender CLOCK_MONOTONIC at write [ns]
};

struct Command {
  std::uint32_t id = 0;             // key
  std::uint64_t step = 0;           // state step answered
  double thrust_n = 0.0;            // [N]
  std::array<double, 3> torque_b{}; // body FLU [N m]
  std::int64_t state_stamp_ns = 0;  // echo of VehicleState::stamp_ns
  std::int64_t stamp_ns = 0;        // agent CLOCK_MONOTONIC at write [ns]
};

// IDL name: kairos::msg::PlanPhase (see the IDL for why).
struct Phase {
  double t_start_s = 0.0;
  double t_tbg_end_s = 0.0;
  std::array<double, 3> center_w{};
  std::array<double, 3> axis_a_w{};
  std::array<double, 3> axis_b_w{};
  double radius_m = 0.0;
  double radius_rate_mps = 0.0;
  double rate_radps = 0.0;
  double phase0_rad = 0.0;
  double climb_mps = 0.0;
  double t_ref_s = 0.0;
  double turns = 0.0;
  double ramp_s = 0.0;
};
using PlanPhase = Phase;

struct Plan {
  static constexpr std::size_t kMaxPhases = 4;
  std::uint32_t vehicle_id = 0;     // key
  std::uint32_t plan_id = 0;
  std::uint32_t n_vehicles = 0;
  std::array<double, 3> target_w{}; // world ENU [m]
  double t_b_s = 0.0;               // absolute sim time [s]
  std::array<double, 3> contact_w{};// world ENU [m]
  double yaw_ref_rad = 0.0;
  std::uint8_t n_phases = 0;        // valid entries in phases
  std::array<Phase, kMaxPhases> phases{};
};

struct SwarmVehicle {
  std::uint32_t id = 0;
  std::uint8_t alive = 0;
  std::array<double, 3> p_w{};
  std::array<double, 3> v_w{};
  std::array<double, 4> q_wb{1.0, 0.0, 0.0, 0.0};
  std::array<double, 3> omega_b{};
};

struct SwarmState {
  static constexpr std::size_t kChunk = 32;  // vehicles per chunk
  std::uint32_t chunk = 0;          // key
  std::uint64_t step = 0;
  double t_s = 0.0;
  std::uint32_t n_total = 0;
  std::uint32_t count = 0;          // valid entries in vehicles
  std::array<SwarmVehicle, kChunk> vehicles{};
};

struct AgentStatus {
  enum Phase : std::uint8_t { kStarting = 0, kWaitingPlan = 1, kFlying = 2, kDone = 3, kError = 4 };
  static constexpr std::size_t kNoteLen = 64;
  std::uint32_t id = 0;             // key
  std::uint8_t phase = kStarting;
  std::uint64_t step = 0;
  std::uint32_t health_flags = 0;
  std::array<char, kNoteLen> note{};  // NUL-terminated

  void set_note(std::string_view s) {
    note.fill('\0');
    std::memcpy(note.data(), s.data(), s.size() < kNoteLen - 1 ? s.size() : kNoteLen - 1);
  }
  std::string note_str() const { return std::string(note.data(), ::strnlen(note.data(), kNoteLen)); }
};

// Field-for-field (bitwise for doubles via ==) equality, used by tests.
bool operator==(const VehicleState& a, const VehicleState& b);
bool operator==(const Command& a, const Command& b);
bool operator==(const Phase& a, const Phase& b);
bool operator==(const Plan& a, const Plan& b);
bool operator==(const SwarmVehicle& a, const SwarmVehicle& b);
bool operator==(const SwarmState& a, const SwarmState& b);
bool operator==(const AgentStatus& a, const AgentStatus& b);
template <class T> bool operator!=(const T& a, const T& b) { return !(a == b); }

}  // namespace kairos::dds::msg
