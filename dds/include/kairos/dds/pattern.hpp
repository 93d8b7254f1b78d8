// Deterministic test patterns: every field of every message gets a distinct
// value derived from (type, index). Used by the conformance and interop suites
// and by kairos-dds-probe (reader mode validates against the same pattern).
#pragma once

#include <cstdint>
#include <string>

#include "kairos/dds/messages.hpp"

namespace kairos::dds::pattern {

// The key of sample `index` is key_of(index) = index % n_keys (n_keys >= 1).
void fill(msg::VehicleState& m, std::uint64_t index, std::uint32_t n_keys = 1);
void fill(msg::Command& m, std::uint64_t index, std::uint32_t n_keys = 1);
void fill(msg::Plan& m, std::uint64_t index, std::uint32_t n_keys = 1);
void fill(msg::SwarmState& m, std::uint64_t index, std::uint32_t n_keys = 1);
void fill(msg::AgentStatus& m, std::uint64_t index, std::uint32_t n_keys = 1);
void fill(msg::TargetFix& m, std::uint64_t index, std::uint32_t n_keys = 1);

template <class T> T make(std::uint64_t index, std::uint32_t n_keys = 1) {
  T m;
  fill(m, index, n_keys);
  return m;
}

// Index encoded in a sample built by fill() (the step / plan_id field).
std::uint64_t index_of(const msg::VehicleState& m);
std::uint64_t index_of(const msg::Command& m);
std::uint64_t index_of(const msg::Plan& m);
std::uint64_t index_of(const msg::SwarmState& m);
std::uint64_t index_of(const msg::AgentStatus& m);
std::uint64_t index_of(const msg::TargetFix& m);

// Empty when m equals make<T>(index_of(m), n_keys); else names the first differing field.
std::string mismatch(const msg::VehicleState& m, std::uint32_t n_keys = 1);
std::string mismatch(const msg::Command& m, std::uint32_t n_keys = 1);
std::string mismatch(const msg::Plan& m, std::uint32_t n_keys = 1);
std::string mismatch(const msg::SwarmState& m, std::uint32_t n_keys = 1);
std::string mismatch(const msg::AgentStatus& m, std::uint32_t n_keys = 1);
std::string mismatch(const msg::TargetFix& m, std::uint32_t n_keys = 1);

}  // namespace kairos::dds::pattern
